# librecording: MCAP files (https://mcap.dev/spec) written and read by our own code (no MCAP package
# in Debian 12), chunk compression (zstd, lz4), salvage of a file whose writer died, the replay's
# production order, and the run-time IDL reader that turns any recorded CDR sample into JSON with the
# schema stored in the file. No DDS here: services/common carries the samples' bytes.
find_package(ZLIB REQUIRED)  # CRC-32
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(swarm_recording
  src/cdr_json.cpp
  src/compression.cpp
  src/idl_schema.cpp
  src/mcap_reader.cpp
  src/mcap_records.cpp
  src/mcap_writer.cpp
  src/production_order.cpp
  src/salvage.cpp
)
add_library(swarm::recording ALIAS swarm_recording)
target_include_directories(swarm_recording PUBLIC include)
target_link_libraries(swarm_recording PUBLIC nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4 fmt::fmt swarm_flags)

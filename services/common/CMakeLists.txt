# What every service shares: the participant wrapper (profiles, type registration, QoS per topic),
# the topic table, message conversions, the event loop, signal handling and logging.
add_library(swarm_dds
  src/convert.cpp
  src/health.cpp
  src/service_main.cpp
  src/log.cpp
  src/participant.cpp
  src/raw_type.cpp
  src/shutdown.cpp
)
add_library(swarm::dds ALIAS swarm_dds)
target_include_directories(swarm_dds PUBLIC include)
target_link_libraries(swarm_dds PUBLIC swarm::msgs swarm::control swarm::scenario CLI11::CLI11 spdlog::spdlog fmt::fmt PRIVATE swarm_flags)

# State files (no DDS): atomic writes and checked reads, for swarm-formation's and swarm-drone's
# --state-file; the unit tests link it too.
add_library(swarm_state_io STATIC src/state_file_io.cpp)
target_include_directories(swarm_state_io PUBLIC include)
target_link_libraries(swarm_state_io PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt swarm_flags)

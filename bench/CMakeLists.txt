# Google Benchmark binaries: every *_benchmark.cpp here becomes one, with the allocation counter.
find_package(benchmark REQUIRED)
file(GLOB SWARM_BENCHMARKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(source IN LISTS SWARM_BENCHMARKS)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} alloc_counter.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit ${PROJECT_SOURCE_DIR}/tests/unit/positioning)
  target_link_libraries(${name} PRIVATE swarm::positioning swarm::control swarm::sim swarm::recording swarmctl_core benchmark::benchmark fmt::fmt swarm_flags)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The recorder's file and the samples' CDR come from the DDS side of swarmctl.
target_link_libraries(recording_benchmark PRIVATE swarmctl_dds)

# The DDS round-latency benchmark (multi-process, not a Google Benchmark): see dds_round_latency.cpp.
add_executable(dds_round_latency dds_round_latency.cpp round_floor.cpp process_stats.cpp)
target_link_libraries(dds_round_latency PRIVATE swarmctl_dds nlohmann_json::nlohmann_json fmt::fmt swarm_flags)
target_compile_definitions(dds_round_latency PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(dds_round_latency swarm-drone swarm-drone-sim swarm-positioning swarm-formation swarmctl)

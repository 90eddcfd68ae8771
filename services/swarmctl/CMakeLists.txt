# swarmctl: the one command a user types. The command logic lives in a library so tests and
# benchmarks drive it without a process.
add_library(swarmctl_core
  locate_json.cpp
  locate_command.cpp
  analyze_command.cpp
  plot_svg.cpp
  simulate_command.cpp
  round_report.cpp
  child_process.cpp
  mission_observer.cpp
  msg_json.cpp
  run_command.cpp
  observe_command.cpp
)
target_include_directories(swarmctl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmctl_core PUBLIC swarm::positioning swarm::control swarm::sim swarm::dds nlohmann_json::nlohmann_json PRIVATE fmt::fmt spdlog::spdlog swarm_flags)
target_compile_definitions(swarmctl_core PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(swarmctl main.cpp)
target_link_libraries(swarmctl PRIVATE swarmctl_core CLI11::CLI11 spdlog::spdlog swarm_flags)

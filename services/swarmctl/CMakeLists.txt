# swarmctl: the one command a user types. The command logic lives in libraries so tests and
# benchmarks drive it without a process: swarmctl_core (locate, simulate, analyze, health; no DDS) and
# swarmctl_dds (run, status, echo and the mission scorer).
add_library(swarmctl_core
  locate_json.cpp
  locate_command.cpp
  analyze_command.cpp
  bound_command.cpp
  integrity_command.cpp
  emissions_command.cpp
  health_command.cpp
  plot_svg.cpp
  simulate_command.cpp
  flight_report.cpp
  flight_plot_svg.cpp
  tune_command.cpp
  round_report.cpp
)
target_include_directories(swarmctl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmctl_core PUBLIC swarm::positioning swarm::control swarm::sim nlohmann_json::nlohmann_json PRIVATE fmt::fmt spdlog::spdlog swarm_flags)

add_library(swarmctl_dds
  child_process.cpp
  supervisor.cpp
  info_command.cpp
  mission_observer.cpp
  flight_observer.cpp
  run_command.cpp
  observe_command.cpp
  plot_command.cpp
  recorder.cpp
  emissions_report.cpp
  recording_file.cpp
  recording_query.cpp
  sample_json.cpp
  recording_mission.cpp
  replay_command.cpp
)
target_link_libraries(swarmctl_dds PUBLIC swarmctl_core swarm::dds swarm::recording PRIVATE swarm_state_io fmt::fmt spdlog::spdlog swarm_flags)
# What a recording names as its build: the commit, from git when the source is a clone.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty OUTPUT_VARIABLE SWARM_BUILD OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE SWARM_BUILD_RC)
if(NOT SWARM_BUILD_RC EQUAL 0 OR SWARM_BUILD STREQUAL "")
  set(SWARM_BUILD "unknown")
endif()
set_source_files_properties(recording_file.cpp PROPERTIES COMPILE_DEFINITIONS "SWARM_BUILD=\"silentswarm ${PROJECT_VERSION} ${SWARM_BUILD}\"")
target_compile_definitions(swarmctl_dds PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The executable: main and one file per command, each registering its own options.
file(GLOB SWARMCTL_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(swarmctl main.cpp ${SWARMCTL_COMMANDS})
target_link_libraries(swarmctl PRIVATE swarmctl_dds CLI11::CLI11 spdlog::spdlog swarm_flags)
install(TARGETS swarmctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

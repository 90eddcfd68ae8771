# The drone agent talks to its drone only through hardware.hpp. swarm-drone, the aircraft's binary,
# links no simulator: its hardware is the replayed sensor log (and, later, an autopilot link).
# swarm-drone-sim hosts the simulator's drones (simulated_drone.cpp links libsim: it IS the simulated
# airframe). tests/integration/firewall_test.cpp checks which binaries carry libsim's symbols.
# The recorded sensor needs no DDS: the unit tests (also under the sanitizers) link it alone.
add_library(swarm_drone_replay STATIC replay_sensor.cpp)
target_include_directories(swarm_drone_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_drone_replay PUBLIC swarm::control PRIVATE nlohmann_json::nlohmann_json fmt::fmt swarm_flags)
# The state file on its own (no DDS): the unit tests read and write it too.
add_library(swarm_drone_state STATIC drone_state.cpp)
target_include_directories(swarm_drone_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_drone_state PUBLIC swarm_state_io PRIVATE fmt::fmt swarm_flags)
add_library(swarm_drone_agent STATIC drone_agent.cpp drone_main.cpp)
target_include_directories(swarm_drone_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_drone_agent PUBLIC swarm_drone_replay swarm_drone_state swarm::dds swarm::control CLI11::CLI11 PRIVATE fmt::fmt spdlog::spdlog swarm_flags)

add_executable(swarm-drone main.cpp)
target_link_libraries(swarm-drone PRIVATE swarm_drone_agent spdlog::spdlog swarm_flags)
add_executable(swarm-drone-sim sim_main.cpp simulated_drone.cpp)
target_link_libraries(swarm-drone-sim PRIVATE swarm_drone_agent swarm::sim spdlog::spdlog swarm_flags)
install(TARGETS swarm-drone swarm-drone-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The drone agent talks to its drone only through hardware.hpp; the simulated drone (it links libsim:
# it IS the simulated airframe) and the replayed sensor log are the implementations main chooses.
# (Positioning and formation must not link libsim.)
# The recorded sensor needs no DDS: the unit tests (also under the sanitizers) link it alone.
add_library(swarm_drone_replay STATIC replay_sensor.cpp)
target_include_directories(swarm_drone_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_drone_replay PUBLIC swarm::control PRIVATE nlohmann_json::nlohmann_json fmt::fmt swarm_flags)
# The state file on its own (no DDS): the unit tests read and write it too.
add_library(swarm_drone_state STATIC drone_state.cpp)
target_include_directories(swarm_drone_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_drone_state PUBLIC swarm_state_io PRIVATE fmt::fmt swarm_flags)
add_library(swarm_drone_agent STATIC drone_agent.cpp)
target_include_directories(swarm_drone_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_drone_agent PUBLIC swarm_drone_replay swarm_drone_state swarm::dds swarm::control PRIVATE fmt::fmt spdlog::spdlog swarm_flags)

add_executable(swarm-drone main.cpp simulated_drone.cpp)
target_link_libraries(swarm-drone PRIVATE swarm_drone_agent swarm::sim spdlog::spdlog swarm_flags)
install(TARGETS swarm-drone RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

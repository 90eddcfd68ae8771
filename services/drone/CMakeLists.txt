# swarm-drone links libsim: it IS the simulated airframe. (Positioning and formation must not.)
add_executable(swarm-drone main.cpp drone_agent.cpp simulated_drone.cpp)
target_link_libraries(swarm-drone PRIVATE swarm::dds swarm::sim swarm_flags)
install(TARGETS swarm-drone RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

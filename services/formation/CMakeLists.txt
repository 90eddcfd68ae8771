# The state file on its own (no DDS): the unit tests read and write it too.
add_library(swarm_formation_state STATIC state_file.cpp)
target_include_directories(swarm_formation_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_formation_state PUBLIC swarm::control PRIVATE swarm_state_io fmt::fmt swarm_flags)

add_executable(swarm-formation main.cpp formation_service.cpp flight_service.cpp)
# The firewall: formation links libcontrol and never libsim.
target_link_libraries(swarm-formation PRIVATE swarm::dds swarm_formation_state swarm_flags)
install(TARGETS swarm-formation RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(swarm-formation main.cpp formation_service.cpp flight_service.cpp)
# The firewall: formation links libcontrol and never libsim.
target_link_libraries(swarm-formation PRIVATE swarm::dds swarm_flags)
install(TARGETS swarm-formation RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

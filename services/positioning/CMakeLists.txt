add_executable(swarm-positioning main.cpp positioning_service.cpp)
# The firewall: positioning links libcontrol (the estimator) and never libsim.
target_link_libraries(swarm-positioning PRIVATE swarm::dds swarm_flags)
install(TARGETS swarm-positioning RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

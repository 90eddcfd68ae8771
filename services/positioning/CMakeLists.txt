# The check of a received measurement on its own: the fuzzer (tests/fuzz) links it too.
add_library(swarm_measurement_check STATIC measurement_check.cpp)
# Only the sample types and schedule.hpp: no participant code (the fuzz build has none).
target_include_directories(swarm_measurement_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/services/common/include)
target_link_libraries(swarm_measurement_check PUBLIC swarm::msgs swarm::control PRIVATE fmt::fmt swarm_flags)

add_executable(swarm-positioning main.cpp positioning_service.cpp)
# The firewall: positioning links libcontrol (the estimator) and never libsim.
target_link_libraries(swarm-positioning PRIVATE swarm::dds swarm_measurement_check swarm_flags)
install(TARGETS swarm-positioning RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Interoperability with a second DDS vendor: Cyclone DDS programs built from the same swarm.idl (idlc,
# no type information: Cyclone 0.10 and Fast DDS 2.9 reject each other's), run against the Fast DDS
# services by interop_test.
enable_language(C)  # idlc generates C
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET swarm_cyclone_msg FILES ${PROJECT_SOURCE_DIR}/idl/dds/swarm.idl NO_TYPE_INFO)

add_executable(cyclone_observer cyclone_observer.cpp)
target_link_libraries(cyclone_observer PRIVATE swarm_cyclone_msg CycloneDDS::ddsc nlohmann_json::nlohmann_json swarm_flags)

add_executable(cyclone_measurement_writer cyclone_measurement_writer.cpp)
target_link_libraries(cyclone_measurement_writer PRIVATE swarm_cyclone_msg CycloneDDS::ddsc swarm::recording swarm_flags)

add_executable(interop_test interop_test.cpp)
target_include_directories(interop_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(interop_test PRIVATE swarmctl_dds swarm::sim GTest::gtest_main fmt::fmt swarm_flags)
target_compile_definitions(interop_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(interop_test cyclone_observer cyclone_measurement_writer swarm-drone swarm-drone-sim swarm-positioning swarm-formation swarmctl)
# One label only: a list ("a;b") inside PROPERTIES is split on its way to the discovery script and
# takes the properties after it along (RUN_SERIAL too: without it two missions could share a domain).
gtest_discover_tests(interop_test PROPERTIES LABELS interop RUN_SERIAL TRUE TIMEOUT 180 DISCOVERY_TIMEOUT 60)

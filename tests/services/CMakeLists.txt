# In-process tests of the services' common code that links the DDS stack (release only: the asan
# preset builds no DDS code).
add_executable(id_list_test id_list_test.cpp)
target_link_libraries(id_list_test PRIVATE swarm::dds GTest::gtest_main swarm_flags)
gtest_discover_tests(id_list_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(profiles_test profiles_test.cpp)
target_link_libraries(profiles_test PRIVATE swarm::dds GTest::gtest_main swarm_flags)
gtest_discover_tests(profiles_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(mission_observer_test mission_observer_test.cpp)
target_link_libraries(mission_observer_test PRIVATE swarmctl_dds GTest::gtest_main swarm_flags)
gtest_discover_tests(mission_observer_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(flight_observer_test flight_observer_test.cpp)
target_link_libraries(flight_observer_test PRIVATE swarmctl_dds GTest::gtest_main swarm_flags)
target_compile_definitions(flight_observer_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flight_observer_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# swarmctl info / plot on recordings, in-process (links the DDS-side swarmctl library: release only).
add_executable(recording_cli_test recording_cli_test.cpp)
target_link_libraries(recording_cli_test PRIVATE swarmctl_dds swarm::sim swarm::recording GTest::gtest_main swarm_flags)
target_compile_definitions(recording_cli_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(recording_cli_test PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# The channel table: every topic once, each with its own recording field.
add_executable(channels_test channels_test.cpp)
target_link_libraries(channels_test PRIVATE swarmctl_dds swarm::recording GTest::gtest_main swarm_flags)
gtest_discover_tests(channels_test PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

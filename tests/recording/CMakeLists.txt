# swarmctl info / plot on recordings, in-process (links the DDS-side swarmctl library: release only).
add_executable(recording_cli_test recording_cli_test.cpp)
target_link_libraries(recording_cli_test PRIVATE swarmctl_dds swarm::sim swarm::recording GTest::gtest_main swarm_flags)
target_include_directories(recording_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_compile_definitions(recording_cli_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(recording_cli_test PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# Every topic in a recording, through the generated type support and the run-time IDL reader alike.
add_executable(recorded_topics_test recorded_topics_test.cpp)
target_link_libraries(recorded_topics_test PRIVATE swarmctl_dds swarm::recording GTest::gtest_main swarm_flags)
target_include_directories(recorded_topics_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_compile_definitions(recorded_topics_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(recorded_topics_test PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

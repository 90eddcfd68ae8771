# Process-level tests of the swarmctl binary.
add_test(NAME swarmctl_locate_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/locate_cli_test.sh $<TARGET_FILE:swarmctl>
                 ${PROJECT_SOURCE_DIR}/scenarios/locate/fy00-fy01-fy04.jsonl)
# Label "cli" only: the asan preset builds the unit tests alone, not the swarmctl binary (which
# brings the DDS stack); locate_command_test covers the same code in-process under the sanitizers.
set_tests_properties(swarmctl_locate_cli PROPERTIES LABELS "cli" TIMEOUT 60)

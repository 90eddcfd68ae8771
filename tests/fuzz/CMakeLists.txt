# libFuzzer targets (clang: the `fuzz` preset, -fsanitize=fuzzer,address,undefined). Under ctest
# (label fuzz) each runs SWARM_FUZZ_SECONDS on its seeds; docs/testing.md has the long command,
# docs/results/2026-12-18-fuzzing.md its figures. The seeds: scenarios/, bench/scenarios/, the
# locate demo's lines, and what the recording and measurement targets write themselves
# (SWARM_FUZZ_SEED_DIR), and regressions/: inputs that crashed a target once, kept as seeds.
set(SWARM_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz target runs under ctest")
add_custom_target(fuzz_targets)

function(swarm_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${F_LIBS} swarm_flags)
  add_dependencies(fuzz_targets ${name})
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${name}> ${CMAKE_CURRENT_BINARY_DIR}/${name} ${SWARM_FUZZ_SECONDS} ${F_SEEDS})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

swarm_fuzz(fuzz_locate_line
  SOURCES locate_line_fuzz.cpp
  LIBS swarmctl_core swarm::positioning nlohmann_json::nlohmann_json fmt::fmt
  SEEDS lines:${PROJECT_SOURCE_DIR}/scenarios/locate/fy00-fy01-fy04.jsonl)
target_include_directories(fuzz_locate_line PRIVATE ${PROJECT_SOURCE_DIR}/services/swarmctl)
swarm_fuzz(fuzz_scenario
  SOURCES scenario_fuzz.cpp
  LIBS swarm::control
  SEEDS dir:${PROJECT_SOURCE_DIR}/scenarios dir:${PROJECT_SOURCE_DIR}/bench/scenarios)
swarm_fuzz(fuzz_recording
  SOURCES recording_fuzz.cpp
  LIBS swarm::recording
  SEEDS self:)
swarm_fuzz(fuzz_measurement
  SOURCES measurement_fuzz.cpp
  LIBS swarm_measurement_check swarm::control
  SEEDS self: dir:${CMAKE_CURRENT_SOURCE_DIR}/regressions/measurement)

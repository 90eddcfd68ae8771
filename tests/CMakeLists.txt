# Test code itself at -O1 (the libraries it tests keep the build type's -O3): the test sources are a
# large part of the release build, and compile faster at -O1.
add_compile_options($<$<CONFIG:Release>:-O1>)

find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: every *_test.cpp under unit/ becomes one executable, labelled "unit" (they run again
# under the asan preset).
file(GLOB_RECURSE SWARM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
# `unit_tests` builds exactly these (the asan preset builds only it: no DDS code under the sanitizers).
add_custom_target(unit_tests)
foreach(source IN LISTS SWARM_UNIT_TESTS)
  get_filename_component(name ${source} NAME_WE)
  add_dependencies(unit_tests ${name})
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_link_libraries(${name} PRIVATE swarm::positioning swarm::control swarm::sim swarm::recording swarmctl_core swarm_drone_replay swarm_drone_state swarm_formation_state GTest::gtest_main fmt::fmt swarm_flags)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()

add_subdirectory(cli)

# libFuzzer targets: the asan preset (clang) builds them with the unit tests.
if(SWARM_FUZZ)
  add_subdirectory(fuzz)
endif()

# Statistical acceptance runs: release only.
if(NOT SWARM_SANITIZE)
  add_executable(noisy_mission_test montecarlo/noisy_mission_test.cpp)
  target_link_libraries(noisy_mission_test PRIVATE swarm::sim GTest::gtest_main swarm_flags)
  target_compile_definitions(noisy_mission_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(noisy_mission_test PROPERTIES LABELS montecarlo DISCOVERY_TIMEOUT 60)
endif()

# Multi-process DDS tests: the real binaries on the loopback-only profile, one domain per test, run
# one at a time (they share /dev/shm and the loopback ports).
if(NOT SWARM_SANITIZE)
  add_executable(dds_mission_test integration/dds_mission_test.cpp integration/dds_flight_test.cpp integration/firewall_test.cpp)
  find_package(ZLIB REQUIRED)  # test support: reading the browser's PNG screenshots
  target_include_directories(dds_mission_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(dds_mission_test PRIVATE swarmctl_dds swarm::sim GTest::gtest_main ZLIB::ZLIB fmt::fmt swarm_flags)
  target_compile_definitions(dds_mission_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(dds_mission_test swarm-drone swarm-drone-sim swarm-positioning swarm-formation swarmctl)
  gtest_discover_tests(dds_mission_test PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 120 DISCOVERY_TIMEOUT 60)

  # Faults: services killed and restarted mid-mission. (One label: gtest_discover_tests
  # flattens a list of labels into the property list, and the properties after it are lost.)
  add_executable(dds_fault_test integration/fault_test.cpp)
  target_include_directories(dds_fault_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(dds_fault_test PRIVATE swarmctl_dds swarm::sim GTest::gtest_main fmt::fmt swarm_flags)
  target_compile_definitions(dds_fault_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(dds_fault_test swarm-drone swarm-drone-sim swarm-positioning swarm-formation swarmctl)
  gtest_discover_tests(dds_fault_test PROPERTIES LABELS fault RUN_SERIAL TRUE TIMEOUT 120 DISCOVERY_TIMEOUT 60)

  # DDS Security: secure missions with make-pki.sh's PKI, outsiders, refused certificates,
  # roles and impersonation.
  add_executable(dds_security_test security/security_test.cpp)
  target_include_directories(dds_security_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(dds_security_test PRIVATE swarmctl_dds swarm::sim GTest::gtest_main fmt::fmt swarm_flags)
  target_compile_definitions(dds_security_test PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(dds_security_test swarm-drone swarm-drone-sim swarm-positioning swarm-formation swarmctl)
  gtest_discover_tests(dds_security_test PROPERTIES LABELS security RUN_SERIAL TRUE TIMEOUT 120 DISCOVERY_TIMEOUT 60)
endif()

# A second DDS vendor (Cyclone DDS) on our topics, both ways; and swarmctl's recording commands.
if(NOT SWARM_SANITIZE)
  add_subdirectory(interop)
  add_subdirectory(recording)
  add_subdirectory(services)
endif()

# Several hosts: network namespaces and a discovery server (root only; skipped otherwise).
add_test(NAME multihost_discovery_server
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns/multihost_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(multihost_discovery_server PROPERTIES LABELS "integration;netns" RUN_SERIAL TRUE TIMEOUT 180 SKIP_RETURN_CODE 77)

# Past one host: three drone hosts of a hundred drones and a ground host, through a discovery server
# (root only; skipped otherwise).
add_test(NAME multihost_300
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns/three_hosts_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(multihost_300 PROPERTIES LABELS "integration;netns" RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)

# DDS Security on the wire: a plain and a secure mission captured in a network namespace of the
# test's own; the measurements' payload is in the plain capture and not in the secure one.
add_test(NAME secure_wire
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns/secure_wire_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(secure_wire PROPERTIES LABELS "security;netns" RUN_SERIAL TRUE TIMEOUT 300 SKIP_RETURN_CODE 77)

# Network faults: random loss (20 %, 40 %) and a drone's link cut for three rounds, in a network
# namespace of the test's own (root only; skipped otherwise). The 0 % level is the other tests'.
add_test(NAME network_faults
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns/network_faults_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} "20 40")
set_tests_properties(network_faults PROPERTIES LABELS "integration;netns;fault" RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)

# Containers: rootful podman builds the image from deploy/docker/Dockerfile and runs the mission
# one container per participant, then deploy/compose.yaml (root only; skipped otherwise). The image
# holds this build's binaries; podman_image_from_source compiles them in the image, as a user's
# `docker build` does (label `long`: not in the presets' runs, about 10 minutes on 2 cores).
add_test(NAME podman_mission
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/containers/podman_mission_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(podman_mission PROPERTIES LABELS "integration;containers" RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)
add_test(NAME podman_image_from_source
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/containers/podman_mission_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --from-source)
set_tests_properties(podman_image_from_source PROPERTIES LABELS "long;containers" RUN_SERIAL TRUE TIMEOUT 1800 SKIP_RETURN_CODE 77)

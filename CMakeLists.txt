cmake_minimum_required(VERSION 3.25)
project(SilentSwarm VERSION 0.1.0 LANGUAGES CXX)

# Bearing-only positioning and formation control for electromagnetically silent UAV swarms.
# The math libraries know nothing of DDS; services/ wires them to topics and commands.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SWARM_WERROR "Treat warnings as errors (on in CI)" OFF)
option(SWARM_BUILD_TESTS "Build the tests" ON)
option(SWARM_BUILD_BENCH "Build the benchmarks" ON)
option(SWARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWARM_FUZZ "Build the libFuzzer targets (clang, with SWARM_SANITIZE)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(cmake/Warnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

add_subdirectory(idl/proto)
add_subdirectory(idl/dds)
add_subdirectory(librecording)
add_subdirectory(libpositioning)
add_subdirectory(libcontrol)
add_subdirectory(libsim)
add_subdirectory(services)

# An install (the container image) is bin/ with the services and swarmctl, plus the Fast DDS
# profiles and the scenarios under share/silentswarm/.
install(FILES deploy/fastdds/loopback.xml deploy/fastdds/network.xml deploy/fastdds/discovery-client.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/silentswarm/fastdds)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/silentswarm/scenarios)
# make-pki.sh, for `swarmctl run --secure` and a user's own PKI (secure mode, docs/operations.md "Security").
install(PROGRAMS deploy/security/make-pki.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/silentswarm/security)

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARM_BUILD_BENCH AND NOT SWARM_SANITIZE)
  add_subdirectory(bench)
endif()

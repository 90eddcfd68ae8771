# Scenario files: the Protobuf schema compiled by protoc at build time, the loader that turns a
# text-format file into a validated Scenario (errors name file, line and field), and the formation
# shapes' registry (shapes/: each shape's limits and layout).
find_package(Protobuf REQUIRED)
set(SWARM_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${SWARM_PROTO_OUT}/swarm/scenario)
add_custom_command(
  OUTPUT ${SWARM_PROTO_OUT}/swarm/scenario/scenario.pb.cc ${SWARM_PROTO_OUT}/swarm/scenario/scenario.pb.h
  COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${SWARM_PROTO_OUT}/swarm/scenario
          ${CMAKE_CURRENT_SOURCE_DIR}/scenario.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario.proto protobuf::protoc
  COMMENT "protoc scenario.proto")

add_library(swarm_scenario
  ${SWARM_PROTO_OUT}/swarm/scenario/scenario.pb.cc
  scenario_file.cpp
  shapes/shapes.cpp
  shapes/circle.cpp
  shapes/cone.cpp
  shapes/hexagon.cpp
  shapes/slot_list.cpp
)
add_library(swarm::scenario ALIAS swarm_scenario)
target_include_directories(swarm_scenario PUBLIC ${SWARM_PROTO_OUT} ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_scenario PUBLIC protobuf::libprotobuf PRIVATE fmt::fmt swarm_flags)
# Generated code is not ours to warn about.
set_source_files_properties(${SWARM_PROTO_OUT}/swarm/scenario/scenario.pb.cc PROPERTIES COMPILE_OPTIONS "-w")

# The DDS topics: fastddsgen turns swarm.idl into C++ types and their type support at build time
# (nothing generated is committed; editing the IDL regenerates).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(SWARM_IDL ${CMAKE_CURRENT_SOURCE_DIR}/swarm.idl)
set(SWARM_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen/swarm/msg)
file(MAKE_DIRECTORY ${SWARM_IDL_OUT})
set(SWARM_IDL_SOURCES ${SWARM_IDL_OUT}/swarm.cxx ${SWARM_IDL_OUT}/swarmPubSubTypes.cxx ${SWARM_IDL_OUT}/swarmTypeObject.cxx)
add_custom_command(
  OUTPUT ${SWARM_IDL_SOURCES} ${SWARM_IDL_OUT}/swarm.h ${SWARM_IDL_OUT}/swarmPubSubTypes.h ${SWARM_IDL_OUT}/swarmTypeObject.h
  # -typeobject: the type objects exist, but are announced in discovery only when asked for
  # (swarm::dds::TypeInformation), since Cyclone DDS 0.10 rejects Fast DDS 2.9's type information.
  COMMAND ${FASTDDSGEN} -cs -typeobject -replace -d ${SWARM_IDL_OUT} ${SWARM_IDL}
  DEPENDS ${SWARM_IDL}
  COMMENT "fastddsgen swarm.idl")

# The IDL's own text, compiled in: a recording stores it as every type's schema (encoding omgidl),
# so tools that never saw this repository decode the samples (docs/recordings.md).
file(READ ${SWARM_IDL} SWARM_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SWARM_IDL})
configure_file(idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/gen/idl_text.cpp @ONLY)

add_library(swarm_msgs ${SWARM_IDL_SOURCES} register_types_once.cpp ${CMAKE_CURRENT_BINARY_DIR}/gen/idl_text.cpp)
add_library(swarm::msgs ALIAS swarm_msgs)
target_include_directories(swarm_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_msgs PUBLIC fastrtps fastcdr)
set_source_files_properties(${SWARM_IDL_SOURCES} PROPERTIES COMPILE_OPTIONS "-w")
# The generated registration runs once per process, not once per sample constructed
# (register_types_once.cpp says why): its definition takes another name here.
set_source_files_properties(${SWARM_IDL_OUT}/swarmTypeObject.cxx PROPERTIES COMPILE_DEFINITIONS "registerswarmTypes=swarm_register_types_uncached")
# The generated code as C++17 (fastddsgen writes C++11): under clang's C++20 rules the comparisons
# in fastcdr's Cdr.h become ambiguous against Fast DDS's templated operator==(T, ReturnCode_t).
set_target_properties(swarm_msgs PROPERTIES CXX_STANDARD 17)

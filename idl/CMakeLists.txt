# The wire contract, compiled by Cyclone's idlc into C types and topic descriptors, built
# once into a static library (idlc_generate alone would add the sources to every consumer).
idlc_generate(TARGET comap_idl_generated
  FILES common.idl scan.idl status.idl task.idl landmark.idl map.idl stereo.idl
  WARNINGS no-implicit-extensibility)
get_target_property(COMAP_IDL_SOURCES comap_idl_generated INTERFACE_SOURCES)
get_target_property(COMAP_IDL_INCLUDES comap_idl_generated INTERFACE_INCLUDE_DIRECTORIES)
add_library(comap_idl STATIC ${COMAP_IDL_SOURCES})
target_include_directories(comap_idl PUBLIC ${COMAP_IDL_INCLUDES})
target_link_libraries(comap_idl PUBLIC CycloneDDS::ddsc)

# The IDL text, embedded as self-contained `omgidl` schemas for MCAP logs: each topic
# family's file with common.idl inlined and preprocessor lines dropped.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/common.idl COMAP_IDL_COMMON_TEXT)
set(COMAP_SCHEMA_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/omgidl_schemas.cpp)
set(COMAP_SCHEMA_BODY "// Generated from idl/*.idl by idl/CMakeLists.txt.\n#include \"dds/omgidl_schemas.h\"\nnamespace comap::dds {\n")
foreach(family scan status task landmark map stereo)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${family}.idl text)
  if(NOT family STREQUAL "map")
    set(text "${COMAP_IDL_COMMON_TEXT}\n${text}")
  endif()
  string(REGEX REPLACE "(^|\n)#[^\n]*" "\\1" text "${text}")
  string(APPEND COMAP_SCHEMA_BODY "const char* ${family}_omgidl_schema() {\n  return R\"comapidl(${text})comapidl\";\n}\n")
endforeach()
string(APPEND COMAP_SCHEMA_BODY "}  // namespace comap::dds\n")
file(WRITE ${COMAP_SCHEMA_SOURCE}.tmp "${COMAP_SCHEMA_BODY}")
configure_file(${COMAP_SCHEMA_SOURCE}.tmp ${COMAP_SCHEMA_SOURCE} COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  common.idl scan.idl status.idl task.idl landmark.idl map.idl stereo.idl)
set(COMAP_SCHEMA_SOURCE ${COMAP_SCHEMA_SOURCE} PARENT_SCOPE)

# The wire contract, compiled by Cyclone's idlc into C types and topic descriptors, built
# once into a static library (idlc_generate alone would add the sources to every consumer).
idlc_generate(TARGET comap_idl_generated
  FILES common.idl scan.idl status.idl task.idl landmark.idl map.idl
  WARNINGS no-implicit-extensibility)
get_target_property(COMAP_IDL_SOURCES comap_idl_generated INTERFACE_SOURCES)
get_target_property(COMAP_IDL_INCLUDES comap_idl_generated INTERFACE_INCLUDE_DIRECTORIES)
add_library(comap_idl STATIC ${COMAP_IDL_SOURCES})
target_include_directories(comap_idl PUBLIC ${COMAP_IDL_INCLUDES})
target_link_libraries(comap_idl PUBLIC CycloneDDS::ddsc)

# A third-party slave in plain C (robot_client.c), built only from the wire contract: its types
# come from running idlc on idl/*.idl here, into a directory of its own; it links Cyclone DDS
# and libm, nothing of comap (not comap_idl either: that library is comap's build of the types).
find_program(COMAP_IDLC idlc REQUIRED)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/types)
set(idl_dir ${PROJECT_SOURCE_DIR}/idl)
set(generated "")
foreach(family common scan status)
  list(APPEND generated ${gen}/${family}.c ${gen}/${family}.h)
endforeach()
add_custom_command(OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${COMAP_IDLC} -Wno-implicit-extensibility -I ${idl_dir} -o ${gen} ${idl_dir}/common.idl
  COMMAND ${COMAP_IDLC} -Wno-implicit-extensibility -I ${idl_dir} -o ${gen} ${idl_dir}/scan.idl
  COMMAND ${COMAP_IDLC} -Wno-implicit-extensibility -I ${idl_dir} -o ${gen} ${idl_dir}/status.idl
  DEPENDS ${idl_dir}/common.idl ${idl_dir}/scan.idl ${idl_dir}/status.idl
  COMMENT "idlc: the third-party client's own C types from idl/*.idl"
  VERBATIM)
add_executable(comap-third-party-client robot_client.c ${generated})
set_target_properties(comap-third-party-client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF UNITY_BUILD OFF)
target_include_directories(comap-third-party-client PRIVATE ${gen})
target_link_libraries(comap-third-party-client PRIVATE CycloneDDS::ddsc m)

# What tests/integration/third_party_client_test.cpp needs to build the client again on its
# own, from the IDL and the source alone (no CMake, no comap include path): the tools,
# Cyclone's headers and library, and readelf to list what the binary links. Written next to
# the binaries.
file(GENERATE OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/third-party-client-toolchain.txt
  CONTENT "cc=${CMAKE_C_COMPILER}
idlc=${COMAP_IDLC}
readelf=${CMAKE_READELF}
dds_include=$<TARGET_PROPERTY:CycloneDDS::ddsc,INTERFACE_INCLUDE_DIRECTORIES>
dds_library=$<TARGET_FILE:CycloneDDS::ddsc>
")

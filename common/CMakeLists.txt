# Pure cores shared by master and slave: no DDS, no logging, no globals.
file(GLOB_RECURSE COMAP_COMMON_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER COMAP_COMMON_SOURCES EXCLUDE REGEX "/dds/|/cloud/|/config/|_main\\.cpp$")
add_library(comap_common STATIC ${COMAP_COMMON_SOURCES})
# Its private implementation holds types of the file's anonymous namespace, which GCC warns
# about (-Wsubobject-linkage) once the file is not the main file of a batch.
set_source_files_properties(range/row_triangulation.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(comap_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(comap_common PUBLIC Eigen3::Eigen opencv_core PRIVATE ZLIB::ZLIB zstd)

# The strict reader every config file goes through (fleet, world, scenario, feature models,
# landmark knowledge): YAML with known keys only, errors naming file:line:col.
add_library(comap_config STATIC ${CMAKE_CURRENT_SOURCE_DIR}/config/yaml_fields.cpp)
target_include_directories(comap_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(comap_config PUBLIC Eigen3::Eigen yaml-cpp)

# The few translation units that include PCL headers.
file(GLOB_RECURSE COMAP_COMMON_PCL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/cloud/*.cpp)
add_library(comap_common_pcl STATIC ${COMAP_COMMON_PCL_SOURCES})
target_link_libraries(comap_common_pcl PUBLIC comap_common comap_pcl)

# The one adapter to Cyclone DDS: RAII entities, QoS profiles, IDL <-> core conversion.
file(GLOB COMAP_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds/*.cpp)
add_library(comap_dds STATIC ${COMAP_DDS_SOURCES} ${COMAP_SCHEMA_SOURCE})
target_link_libraries(comap_dds PUBLIC comap_common comap_idl CycloneDDS::ddsc CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)

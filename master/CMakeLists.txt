# The master: its cores (validation, durable store, fusion, landmarks; master/lib), its DDS
# node (master/node) and the processes comap-master and comap-query (master/app). None of
# them links the simulator.
file(GLOB_RECURSE COMAP_MASTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
add_library(comap_master STATIC ${COMAP_MASTER_SOURCES})
# Their private implementations hold types of the file's anonymous namespace, which GCC warns
# about (-Wsubobject-linkage) once the file is not the main file of a batch. Ceres is heavy
# too: the pose graph is best compiled on its own.
set_source_files_properties(lib/scan_store.cpp lib/pose_graph/pose_graph.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(comap_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_master PUBLIC comap_common comap_config SQLite::SQLite3
  nlohmann_json::nlohmann_json ${OpenCV_LIBS} Ceres::ceres)

file(GLOB COMAP_MASTER_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/node/*.cpp)
add_library(comap_master_node STATIC ${COMAP_MASTER_NODE_SOURCES})
target_include_directories(comap_master_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(comap_master_node PUBLIC comap_master comap_dds spdlog::spdlog)

add_executable(comap-master ${CMAKE_CURRENT_SOURCE_DIR}/app/comap_master_main.cpp)
target_link_libraries(comap-master PRIVATE comap_master_node CLI11::CLI11 spdlog::spdlog)
# The operator's tool: writes PLY/PCD through PCL, so it is the one app that links it.
add_executable(comap-query ${CMAKE_CURRENT_SOURCE_DIR}/app/comap_query_main.cpp)
target_link_libraries(comap-query PRIVATE comap_dds comap_common_pcl CLI11::CLI11
  nlohmann_json::nlohmann_json)

# Shipped data: copied beside the build's bin/ (share/comap, process/data_files.h) and installed.
comap_ship_data(master/models/landmarks.yaml)
install(TARGETS comap-master comap-query RUNTIME DESTINATION bin)

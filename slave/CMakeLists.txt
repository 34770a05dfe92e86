# The slave: its cores (texture, features, 3DTK import, the outbox and its SQLite store;
# slave/lib), its DDS node (slave/node) and comap-slave (slave/app). None of them links the simulator.
file(GLOB_RECURSE COMAP_SLAVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
add_library(comap_slave STATIC ${COMAP_SLAVE_SOURCES})
target_include_directories(comap_slave PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_slave PUBLIC comap_common comap_config SQLite::SQLite3 ${OpenCV_LIBS})

file(GLOB COMAP_SLAVE_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/node/*.cpp)
add_library(comap_slave_node STATIC ${COMAP_SLAVE_NODE_SOURCES})
target_include_directories(comap_slave_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(comap_slave_node PUBLIC comap_slave comap_dds spdlog::spdlog
  nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(comap-slave ${CMAKE_CURRENT_SOURCE_DIR}/app/comap_slave_main.cpp)
target_link_libraries(comap-slave PRIVATE comap_slave_node CLI11::CLI11 spdlog::spdlog)

comap_ship_data(slave/models/features.yaml)
install(TARGETS comap-slave RUNTIME DESTINATION bin)

# Slave cores (sources, outbox, range processing) and the comap-slave process.
file(GLOB_RECURSE COMAP_SLAVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
list(FILTER COMAP_SLAVE_SOURCES EXCLUDE REGEX "_pcl\\.cpp$")
comap_folder_library(comap_slave "${COMAP_SLAVE_SOURCES}" ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_slave ${COMAP_LINK_SCOPE} comap_common comap_config ${OpenCV_LIBS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/comap_slave_main.cpp)
  add_executable(comap-slave ${CMAKE_CURRENT_SOURCE_DIR}/app/comap_slave_main.cpp)
  target_link_libraries(comap-slave PRIVATE comap_slave comap_dds comap_sim_harness CLI11::CLI11 spdlog::spdlog)
  target_compile_definitions(comap-slave PRIVATE COMAP_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
endif()

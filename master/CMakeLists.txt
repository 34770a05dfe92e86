# Master cores (validation, durable store, fusion, queries) and the comap-master process.
file(GLOB_RECURSE COMAP_MASTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
comap_folder_library(comap_master "${COMAP_MASTER_SOURCES}" ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_master ${COMAP_LINK_SCOPE} comap_common comap_config SQLite::SQLite3 nlohmann_json::nlohmann_json
  ${OpenCV_LIBS})

foreach(tool comap-master comap-query)
  string(REPLACE "-" "_" stem ${tool})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/${stem}_main.cpp)
    add_executable(${tool} ${CMAKE_CURRENT_SOURCE_DIR}/app/${stem}_main.cpp)
    if(tool STREQUAL "comap-master")
      target_link_libraries(${tool} PRIVATE comap_sim_harness)
    endif()
    target_link_libraries(${tool} PRIVATE comap_master comap_dds comap_common_pcl CLI11::CLI11
      nlohmann_json::nlohmann_json spdlog::spdlog)
    target_compile_definitions(${tool} PRIVATE COMAP_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

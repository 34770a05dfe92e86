# The simulation library (world, simulated RoSi, camera and stereo renderer, scenarios, map
# evaluation) and comap-sim.
file(GLOB_RECURSE COMAP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
comap_folder_library(comap_sim "${COMAP_SIM_SOURCES}" ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_sim ${COMAP_LINK_SCOPE} comap_common comap_config opencv_core opencv_imgproc)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tool/comap_sim_main.cpp)
  file(GLOB COMAP_SIM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
  add_executable(comap-sim ${COMAP_SIM_TOOL_SOURCES})
  target_link_libraries(comap-sim PRIVATE comap_sim comap_slave comap_dds comap_common_pcl CLI11::CLI11
    nlohmann_json::nlohmann_json)
  target_compile_definitions(comap-sim PRIVATE COMAP_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
endif()

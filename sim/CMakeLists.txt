# The simulation library (world, simulated RoSi, camera and stereo renderer, scenarios, map
# evaluation) and comap-sim.
file(GLOB_RECURSE COMAP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
comap_folder_library(comap_sim "${COMAP_SIM_SOURCES}" ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_sim ${COMAP_LINK_SCOPE} comap_common comap_config opencv_core opencv_imgproc)

# What joins the simulator to the robots' code: the simulated slave's scans, the master's
# simulated stereo stream, the landmark learning and evaluation against the truth. The robots
# never link it; it depends on them.
file(GLOB COMAP_SIM_HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/harness/*.cpp)
add_library(comap_sim_harness STATIC ${COMAP_SIM_HARNESS_SOURCES})
target_include_directories(comap_sim_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/harness)
target_link_libraries(comap_sim_harness PUBLIC comap_sim comap_master comap_slave
  nlohmann_json::nlohmann_json ${OpenCV_LIBS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tool/comap_sim_main.cpp)
  file(GLOB COMAP_SIM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
  add_executable(comap-sim ${COMAP_SIM_TOOL_SOURCES})
  target_link_libraries(comap-sim PRIVATE comap_sim_harness comap_sim comap_slave comap_dds comap_common_pcl CLI11::CLI11
    nlohmann_json::nlohmann_json)
  target_compile_definitions(comap-sim PRIVATE COMAP_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
endif()

# The simulation library (world, simulated RoSi, camera and stereo renderer, scenarios, map and
# landmark-map evaluation): depends on common only.
file(GLOB_RECURSE COMAP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
add_library(comap_sim STATIC ${COMAP_SIM_SOURCES})
target_include_directories(comap_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(comap_sim PUBLIC comap_common comap_config nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc)

# What joins the simulator to the robots' code: the simulated slave's scans and scan source,
# the master's simulated stereo camera, the landmark learning and evaluation against the
# truth. The robots never link it; it depends on them.
file(GLOB COMAP_SIM_HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/harness/*.cpp)
add_library(comap_sim_harness STATIC ${COMAP_SIM_HARNESS_SOURCES})
target_include_directories(comap_sim_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/harness)
target_link_libraries(comap_sim_harness PUBLIC comap_sim comap_master comap_slave
  comap_slave_node nlohmann_json::nlohmann_json ${OpenCV_LIBS})

file(GLOB COMAP_SIM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tool/*.cpp)
add_executable(comap-sim ${COMAP_SIM_TOOL_SOURCES})
target_link_libraries(comap-sim PRIVATE comap_sim_harness comap_dds comap_common_pcl
  CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)

comap_ship_data(sim/scenarios/office.yaml sim/scenarios/office-exact.yaml sim/worlds/office.yaml
  sim/worlds/office-open.yaml sim/worlds/corridor-12.yaml)
install(TARGETS comap-sim RUNTIME DESTINATION bin)

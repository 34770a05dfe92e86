# One test binary per mirrored folder; every *_test.cpp under it is part of that binary.
include(GoogleTest)
set(COMAP_SOURCE_ROOT ${PROJECT_SOURCE_DIR})
set(COMAP_SHARED_DATA ${PROJECT_SOURCE_DIR}/../shared/data)

# comap_test_binary(name folder [SERIAL gtest-filter] libraries...): the tests the filter
# matches run alone (RUN_SERIAL): their figures are about the process under test, and another
# test sharing the two cores would make them figures about the machine.
function(comap_test_binary name folder)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "SERIAL" "")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  # Compiled in batches (COMAP_UNITY in the top CMakeLists.txt): so that the files of one
  # batch never meet, each test file keeps its helpers in a namespace named after the file
  # (namespace <file>_test), not in an anonymous one.
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gmock
    GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    COMAP_SOURCE_ROOT="${COMAP_SOURCE_ROOT}"
    COMAP_SHARED_DATA="${COMAP_SHARED_DATA}"
    COMAP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(arg_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_SERIAL}"
      PROPERTIES TIMEOUT 600)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_SERIAL}"
      PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

comap_test_binary(comap_common_tests common comap_common comap_common_pcl comap_dds comap_config)
comap_test_binary(comap_sim_tests sim comap_sim_harness comap_sim comap_common comap_common_pcl)
comap_test_binary(comap_master_tests master comap_master_node comap_sim_harness comap_slave comap_common)
comap_test_binary(comap_slave_tests slave comap_slave_node comap_sim comap_common)
comap_test_binary(comap_integration_tests integration SERIAL "Robustness.AFlood*" comap_master comap_dds comap_common comap_common_pcl
  nlohmann_json::nlohmann_json)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/comap_bench_main.cpp)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(comap-bench ${bench_sources})
  target_link_libraries(comap-bench PRIVATE comap_sim_harness comap_master_node comap_slave_node comap_sim comap_dds
    comap_common comap_common_pcl benchmark::benchmark nlohmann_json::nlohmann_json CLI11::CLI11)
  target_compile_definitions(comap-bench PRIVATE COMAP_SOURCE_ROOT="${COMAP_SOURCE_ROOT}"
    COMAP_SHARED_DATA="${COMAP_SHARED_DATA}" COMAP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  target_include_directories(comap-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # PCL's registration (GICP, ICP) for bench/registration_bench.cpp only.
  find_package(PCL REQUIRED COMPONENTS registration)
  target_link_libraries(comap-bench PRIVATE ${PCL_REGISTRATION_LIBRARIES})
  # GCC 12 reports -Warray-bounds inside PCL's GICP and Eigen's Umeyama as they are inlined
  # here (not in comap code); keep the build's warnings meaningful.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bench/registration_bench.cpp
    PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
endif()

# A hostile or suspended client for the robustness tests (tests/integration/robustness_test.cpp).
add_executable(comap-stuck-reader ${CMAKE_CURRENT_SOURCE_DIR}/tools/stuck-reader/stuck_reader_main.cpp)
target_link_libraries(comap-stuck-reader PRIVATE comap_dds CLI11::CLI11)
add_dependencies(comap_integration_tests comap-stuck-reader)

# The load benchmark (./comap bench load): a master and many replaying slaves on this host.
add_executable(comap-load-bench ${CMAKE_CURRENT_SOURCE_DIR}/tools/load-bench/load_bench_main.cpp)
target_link_libraries(comap-load-bench PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11)
target_include_directories(comap-load-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(comap-load-bench PRIVATE COMAP_SOURCE_ROOT="${COMAP_SOURCE_ROOT}"
  COMAP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
if(TARGET comap-bench)
  add_dependencies(comap_integration_tests comap-bench)
endif()

# A third-party slave in C, from the wire contract and the IDL only
# (tests/integration/third_party_client_test.cpp runs it).
add_subdirectory(third_party_client)
add_dependencies(comap_integration_tests comap-third-party-client)

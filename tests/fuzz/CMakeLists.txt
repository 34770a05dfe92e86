# libFuzzer targets for every path that reads bytes from outside: an incoming scan's CDR
# (decode, conversion, validation, and what the master computes from an accepted scan), a
# stereo frame's CDR, MCAP logs, and every config file. A project of its own, built with
# clang and -fsanitize=fuzzer,address,undefined into build-fuzz/ (./comap fuzz, ./comap test),
# compiling only the sources these paths need; the GCC Release build never sees it.
cmake_minimum_required(VERSION 3.22)
project(comap_fuzz C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
get_filename_component(COMAP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# UB aborts (a finding, not a log line); libFuzzer's coverage in every comap file.
set(COMAP_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer)
add_compile_options(-Wall -Wextra ${COMAP_SANITIZE} -fsanitize=fuzzer-no-link)
add_link_options(${COMAP_SANITIZE})

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)

# The wire types, from the project's IDL (dds/topics.h names every topic's type).
set(COMAP_IDL_FILES)
foreach(family common scan status task landmark map stereo)
  list(APPEND COMAP_IDL_FILES ${COMAP_ROOT}/idl/${family}.idl)
endforeach()
idlc_generate(TARGET comap_fuzz_idl_generated FILES ${COMAP_IDL_FILES}
  WARNINGS no-implicit-extensibility)
get_target_property(COMAP_IDL_SOURCES comap_fuzz_idl_generated INTERFACE_SOURCES)
get_target_property(COMAP_IDL_INCLUDES comap_fuzz_idl_generated INTERFACE_INCLUDE_DIRECTORIES)

# Only the translation units the fuzzed paths reach, instrumented.
set(C ${COMAP_ROOT}/common)
add_library(comap_fuzz_sources STATIC
  ${COMAP_IDL_SOURCES}
  ${C}/dds/cdr.cpp ${C}/dds/scan_convert.cpp ${C}/dds/stereo_convert.cpp
  ${C}/camera/pinhole_camera.cpp ${C}/geometry/pose.cpp ${C}/scan/robot_id.cpp
  ${C}/text/printable.cpp ${C}/map/scan_points.cpp ${C}/map/voxel_map.cpp ${C}/range/range_image.cpp
  ${C}/range/beam_grid.cpp ${C}/range/row_triangulation.cpp ${C}/range/textured_mesh.cpp
  ${C}/log/mcap_reader.cpp ${C}/log/mcap_records.cpp ${C}/log/mcap_writer.cpp
  ${C}/config/yaml_fields.cpp
  ${COMAP_ROOT}/master/lib/scan_validator.cpp
  ${COMAP_ROOT}/master/lib/fleet_config.cpp
  ${COMAP_ROOT}/master/lib/landmarks/landmark_knowledge_io.cpp
  ${COMAP_ROOT}/master/lib/landmarks/landmark_knowledge.cpp
  ${COMAP_ROOT}/slave/lib/feature_model.cpp
  ${COMAP_ROOT}/sim/lib/world_reader.cpp ${COMAP_ROOT}/sim/lib/world.cpp
  ${COMAP_ROOT}/sim/lib/scenario.cpp ${COMAP_ROOT}/sim/lib/wheel_odometry.cpp)
target_include_directories(comap_fuzz_sources PUBLIC ${C} ${COMAP_ROOT}/master/lib
  ${COMAP_ROOT}/slave/lib ${COMAP_ROOT}/sim/lib ${COMAP_IDL_INCLUDES})
target_link_libraries(comap_fuzz_sources PUBLIC CycloneDDS::ddsc Eigen3::Eigen opencv_core opencv_imgproc
  yaml-cpp ZLIB::ZLIB zstd)

# Seeds from the shipped files: configs copied as they are, scans and MCAP logs cut down from
# the shipped logs by comap-fuzz-seeds (small inputs keep the fuzzers fast).
add_executable(comap-fuzz-seeds seeds_main.cpp)
target_link_libraries(comap-fuzz-seeds PRIVATE comap_fuzz_sources)
target_compile_definitions(comap-fuzz-seeds PRIVATE COMAP_SOURCE_ROOT="${COMAP_ROOT}")

set(COMAP_CORPUS ${CMAKE_BINARY_DIR}/corpus)
function(comap_fuzz_seeds target)
  foreach(file ${ARGN})
    get_filename_component(name ${file} NAME)
    configure_file(${COMAP_ROOT}/${file} ${COMAP_CORPUS}/${target}/seeds/${name} COPYONLY)
  endforeach()
  file(GLOB hand_made ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}/*)
  foreach(file ${hand_made})
    get_filename_component(name ${file} NAME)
    configure_file(${file} ${COMAP_CORPUS}/${target}/seeds/${name} COPYONLY)
  endforeach()
endfunction()

comap_fuzz_seeds(fuzz_fleet_config deployments/fleets/office.yaml)
comap_fuzz_seeds(fuzz_landmark_knowledge master/models/landmarks.yaml)
comap_fuzz_seeds(fuzz_measured_objects)
comap_fuzz_seeds(fuzz_feature_models slave/models/features.yaml)
comap_fuzz_seeds(fuzz_scenario sim/scenarios/office.yaml sim/scenarios/office-exact.yaml)
comap_fuzz_seeds(fuzz_world sim/worlds/office.yaml)
comap_fuzz_seeds(fuzz_scan_cdr)
comap_fuzz_seeds(fuzz_stereo_cdr)
comap_fuzz_seeds(fuzz_mcap_reader)

set(COMAP_FUZZ_TARGETS fuzz_scan_cdr fuzz_stereo_cdr fuzz_mcap_reader fuzz_fleet_config
  fuzz_landmark_knowledge fuzz_measured_objects fuzz_feature_models fuzz_scenario fuzz_world)
# The longest input each config target is given (libFuzzer's -max_len; by default the largest
# seed or 4 KB). yaml-cpp costs a few microseconds per byte under ASan (its node tree is
# several allocations per scalar), so the input size sets the rate; a compact seed under
# corpus/<target>/ carries every section of its schema within the bound (the shipped file,
# where longer, is cut to it). Binary targets keep the default (their seeds are cut small).
set(COMAP_FUZZ_MAX_LEN_fuzz_fleet_config 1024)
set(COMAP_FUZZ_MAX_LEN_fuzz_measured_objects 1024)
set(COMAP_FUZZ_MAX_LEN_fuzz_landmark_knowledge 2048)
set(COMAP_FUZZ_MAX_LEN_fuzz_feature_models 2048)
set(COMAP_FUZZ_MAX_LEN_fuzz_scenario 2048)
set(COMAP_FUZZ_MAX_LEN_fuzz_world 2048)
# Seconds each target runs under ctest (./comap test); ./comap fuzz runs them longer.
set(COMAP_FUZZ_TEST_SECONDS 10 CACHE STRING "seconds per fuzz target under ctest")
set(COMAP_FUZZ_UNIT_TIMEOUT 60 CACHE STRING "wall-clock seconds one input may run before libFuzzer reports a hang")
enable_testing()
add_custom_target(comap_fuzz_corpus
  COMMAND comap-fuzz-seeds ${COMAP_CORPUS}
  BYPRODUCTS ${COMAP_CORPUS}/fuzz_scan_cdr/seeds/generated.stamp
  COMMENT "cutting fuzz seeds from the shipped logs")
foreach(target ${COMAP_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE comap_fuzz_sources)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(${target} comap_fuzz_corpus)
  # The working corpus grows in corpus/<target>/work; the seeds stay as generated.
  file(MAKE_DIRECTORY ${COMAP_CORPUS}/${target}/work)
  # The target's own flags, also read by ./comap fuzz from build-fuzz/<target>.flags.
  # -timeout is wall clock: on a loaded 2-core machine (a build beside the fuzzers) a 0.1-0.7 s
  # input was seen to pass 10 s. A hang still ends the run, a minute later.
  set(flags -timeout=${COMAP_FUZZ_UNIT_TIMEOUT})
  if(DEFINED COMAP_FUZZ_MAX_LEN_${target})
    list(APPEND flags -max_len=${COMAP_FUZZ_MAX_LEN_${target}})
  endif()
  string(JOIN " " flags_line ${flags})
  file(WRITE ${CMAKE_BINARY_DIR}/${target}.flags "${flags_line}\n")
  add_test(NAME ${target}
    COMMAND ${target} -max_total_time=${COMAP_FUZZ_TEST_SECONDS} -print_final_stats=1 ${flags}
      -rss_limit_mb=2048 -artifact_prefix=${CMAKE_BINARY_DIR}/${target}-
      ${COMAP_CORPUS}/${target}/work ${COMAP_CORPUS}/${target}/seeds)
  set_tests_properties(${target} PROPERTIES TIMEOUT 300)
endforeach()

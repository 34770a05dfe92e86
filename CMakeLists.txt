cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's PCL config pulls in VTK, whose MPI target needs it.
project(comap C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
# A clean build on two cores is dominated by headers every file shares (CLI11, JSON, Eigen,
# OpenCV, GoogleTest): compiled in batches they are parsed and instantiated once per batch.
# Files keep their helpers in namespaces of their own (or anonymous ones with distinct names)
# so that the files of one batch never meet. -DCOMAP_UNITY=OFF builds file by file.
option(COMAP_UNITY "compile the files of each target in batches" ON)
set(CMAKE_UNITY_BUILD ${COMAP_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL REQUIRED COMPONENTS common io features surface kdtree search)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
endif()

# PCL-heavy headers live in few translation units; this target carries PCL's usage
# requirements for exactly those.
add_library(comap_pcl INTERFACE)
target_include_directories(comap_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(comap_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(comap_pcl INTERFACE ${PCL_DEFINITIONS})

# Data the binaries ship with (paths relative to the source root): copied to
# <build>/share/comap/<path> at configure time, installed to <prefix>/share/comap/<path>.
# The binaries find it from their own location (common/process/data_files.h).
function(comap_ship_data)
  foreach(path ${ARGN})
    get_filename_component(dir ${path} DIRECTORY)
    configure_file(${PROJECT_SOURCE_DIR}/${path} ${CMAKE_BINARY_DIR}/share/comap/${path} COPYONLY)
    install(FILES ${PROJECT_SOURCE_DIR}/${path} DESTINATION share/comap/${dir})
  endforeach()
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(master)
add_subdirectory(slave)
add_subdirectory(sim)

enable_testing()
add_subdirectory(tests)

cmake_minimum_required(VERSION 3.16)
project(doornav VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the particle filters and the simulator are hot loops.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

option(DOORNAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DOORNAV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer binaries of tests/fuzz (clang; scripts/fuzz.sh sets this).
option(DOORNAV_FUZZ "Build the libFuzzer targets" OFF)

# Every dependency is a Debian package (scripts/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(ZLIB REQUIRED)

# Debian's split OpenCV -dev packages (core, imgproc, imgcodecs) ship no CMake
# config, so the three libraries are found by hand.
find_path(DOORNAV_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(doornav_opencv INTERFACE)
target_include_directories(doornav_opencv SYSTEM INTERFACE ${DOORNAV_OPENCV_INCLUDE_DIR})
foreach(module core imgproc imgcodecs)
  find_library(DOORNAV_OPENCV_${module} opencv_${module} REQUIRED)
  target_link_libraries(doornav_opencv INTERFACE ${DOORNAV_OPENCV_${module}})
endforeach()

# Modules, in layering order (DESIGN.md "Data flow"): a module links only what
# it may include, so a wrong include fails to link.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(mapping)
add_subdirectory(localization)
add_subdirectory(planning)
add_subdirectory(navigation)
add_subdirectory(server)
add_subdirectory(app)

if(DOORNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(DOORNAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(DOORNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

cmake_minimum_required(VERSION 3.25)
# C is enabled because CMake's FindHDF5 probes the C compiler.
project(gouge VERSION 0.1.0 DESCRIPTION "SIMD DEM engine for sheared granular gouge" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GOUGE_NATIVE "Compile everything with -march=native (no runtime SIMD dispatch needed)" OFF)
option(GOUGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GOUGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GOUGE_BUILD_BENCH "Build gouge-bench (Google Benchmark)" ON)

include(GNUInstallDirs)
include(cmake/GougeWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
# Debian's xsimd 8.1 target links xtl, so xtl must be found first.
find_package(xtl REQUIRED)
find_package(xsimd REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)

if(GOUGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GOUGE_NATIVE)
  add_compile_options(-march=native)
endif()

add_subdirectory(kernel)
add_subdirectory(breakage)
add_subdirectory(runtime)
add_subdirectory(tools/analysis)
add_subdirectory(jobs)

add_subdirectory(bench)

if(GOUGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(tests/install)
endif()

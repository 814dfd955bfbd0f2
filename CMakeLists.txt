cmake_minimum_required(VERSION 3.25)
project(psplab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PSPLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PSPLAB_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(PSPLAB_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(PSPLAB_UNITY_BUILD "Compile each target's sources in batches of 8 (a fifth of the compile time)" ON)
option(PSPLAB_FUZZ "Build only the engine and the JSON fuzz target (preset fuzz: clang, libFuzzer, ASan/UBSan)" OFF)

# Every dependency comes from a Debian 12 package (see scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

add_library(psplab_warnings INTERFACE)
target_compile_options(psplab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${PSPLAB_WARNINGS_AS_ERRORS}>:-Werror>)

# Batches of sources share one parse of the JSON, Eigen, GoogleTest and Beast headers and one
# instantiation of their templates: the build takes a fraction of the time on two cores. A
# file-local name must then be unique within its folder (the batch compiles as one file).
set(CMAKE_UNITY_BUILD ${PSPLAB_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

add_subdirectory(engine)
if(PSPLAB_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(server)
add_subdirectory(tools/bench_ws)

if(PSPLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PSPLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

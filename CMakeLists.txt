cmake_minimum_required(VERSION 3.25)
project(lucent VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the renderer and normal estimation are useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LUCENT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LUCENT_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(LUCENT_BUILD_FUZZERS "Build libFuzzer targets for the readers (clang; instruments the whole build)" OFF)
option(LUCENT_BUILD_VIEWER "Build the GLFW/ImGui viewer and the GL renderer" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(nanoflann REQUIRED)

# Shared compiler flags, carried by INTERFACE targets (as pbrt-v4 does).
add_library(lucent_warnings INTERFACE)
target_compile_options(lucent_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
add_library(lucent_opt INTERFACE)
target_compile_options(lucent_opt INTERFACE $<$<CONFIG:Release>:-O3>)

if(LUCENT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LUCENT_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Coverage for libFuzzer and address/undefined checks everywhere; page CRCs are not
  # enforced (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION) so mutations reach the decoders.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g
                      -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src/lucent)
add_subdirectory(apps/lucent)

if(LUCENT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(LUCENT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(LUCENT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

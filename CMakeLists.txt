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
# -fPIC for the static libraries too: a Python extension module will link them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(LUCENT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LUCENT_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(LUCENT_BUILD_FUZZERS "Build libFuzzer targets for the readers (clang; instruments the whole build)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)  # background photos (--bg-image), Debian's libjpeg62-turbo-dev
find_package(nanoflann REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # `lucent planes --json`, the viewer's view files

# The GL renderer and viewer are optional: AUTO builds them when their Debian packages
# (libepoxy-dev, libegl-dev, libglfw3-dev, libimgui-dev) are all
# present, so the core build never breaks without them.
set(LUCENT_BUILD_VIEWER AUTO CACHE STRING "Build the GL renderer and the GLFW/ImGui viewer: ON, OFF or AUTO")
set_property(CACHE LUCENT_BUILD_VIEWER PROPERTY STRINGS ON OFF AUTO)
if(NOT LUCENT_BUILD_VIEWER STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(Epoxy QUIET IMPORTED_TARGET epoxy)
    pkg_check_modules(Imgui QUIET IMPORTED_TARGET imgui)
  endif()
  find_package(OpenGL QUIET COMPONENTS EGL)
  find_package(glfw3 3.3 QUIET)
  set(_missing "")
  foreach(dep Epoxy Imgui OpenGL_EGL glfw3)
    if(NOT ${dep}_FOUND)
      list(APPEND _missing ${dep})
    endif()
  endforeach()
  if(_missing STREQUAL "")
    set(LUCENT_VIEWER ON)
  elseif(LUCENT_BUILD_VIEWER STREQUAL "AUTO")
    message(STATUS "Lucent: not building the viewer (missing: ${_missing})")
    set(LUCENT_VIEWER OFF)
  else()
    message(FATAL_ERROR "LUCENT_BUILD_VIEWER=ON but missing: ${_missing}")
  endif()
else()
  set(LUCENT_VIEWER OFF)
endif()

# MPI (`mpirun -np P lucent render|normals`, apps/lucent/MpiRanks.cpp) is optional too:
# AUTO builds it when Debian's OpenMPI (openmpi-bin, libopenmpi-dev) is installed. Only
# the lucent command links it; the library (liblucent.so) never does.
set(LUCENT_MPI AUTO CACHE STRING "Build the MPI front end of lucent render and normals: ON, OFF or AUTO")
set_property(CACHE LUCENT_MPI PROPERTY STRINGS ON OFF AUTO)
set(LUCENT_WITH_MPI OFF)
if(NOT LUCENT_MPI STREQUAL "OFF")
  enable_language(C)  # FindMPI's C component probes with the C compiler
  find_package(MPI QUIET COMPONENTS C)
  if(MPI_C_FOUND)
    set(LUCENT_WITH_MPI ON)
  elseif(LUCENT_MPI STREQUAL "AUTO")
    message(STATUS "Lucent: not building the MPI front end (no MPI C library: apt-get install openmpi-bin libopenmpi-dev)")
  else()
    message(FATAL_ERROR "LUCENT_MPI=ON but no MPI C library was found (apt-get install openmpi-bin libopenmpi-dev)")
  endif()
endif()

# Shared compiler flags, carried by INTERFACE targets (as pbrt-v4 does).
# -Wconversion is on for every module, apps, tests and benchmarks: a trial build with it
# (g++ 12) gave one warning, in io (int to uint8_t), now fixed; 0 elsewhere. Not on:
# -Wsign-conversion (not part of C++'s -Wconversion), 39 warnings, 34 of them in io
# (LasReader/LasWriter, mostly an int axis loop index used as a subscript or offset).
add_library(lucent_warnings INTERFACE)
target_compile_options(lucent_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
add_library(lucent_opt INTERFACE)
# -fno-trapping-math changes no result (Lucent never traps on FP exceptions); it lets the
# compiler turn the selects in the splat loops into vector blends.
target_compile_options(lucent_opt INTERFACE $<$<CONFIG:Release>:-O3> -fno-trapping-math)
# x86-64-v2 (SSE4.2, CPUs since 2009) turns std::floor into one instruction: the splat
# loops floor five times per point. `native` tunes for the build machine.
set(LUCENT_ARCH "x86-64-v2" CACHE STRING "-march for x86-64 builds (empty: the compiler's default)")
if(LUCENT_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(lucent_opt INTERFACE -march=${LUCENT_ARCH})
endif()

include(cmake/LucentPython.cmake)
include(cmake/LucentVersion.cmake)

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
if(LUCENT_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/LucentInstall.cmake)
include(cmake/LucentPackage.cmake)
if(LUCENT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(LUCENT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

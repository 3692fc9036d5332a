# One GoogleTest binary per module: lucent_<module>_tests.
# Real scans live beside the checkout in ../shared/data; tests that read them skip when
# the folder is absent (a user's clone does not have it).
set(LUCENT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of real scans for tests")

function(lucent_add_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  set(target lucent_${module}_tests)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest_main lucent_warnings lucent_opt)
  target_compile_definitions(${target} PRIVATE
    LUCENT_SHARED_DATA_DIR="${LUCENT_SHARED_DATA_DIR}"
    LUCENT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # NO_PRETTY_VALUES: ctest names are gtest's own (Suite.Test/name from the name
  # generator). Without it CMake appends "# GetParam() = <the parameter's bytes>", which
  # for a struct holding pointers and padding changes from one discovery to the next.
  if(ARG_LABELS)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
  endif()
endfunction()

add_subdirectory(lazperf)  # before the tests that decode with it
add_subdirectory(core)
add_subdirectory(camera)
add_subdirectory(shading)
add_subdirectory(analysis)
add_subdirectory(figures)
add_subdirectory(spbr)
add_subdirectory(render_cpu)
add_subdirectory(io)
add_subdirectory(scene)
add_subdirectory(index)
add_subdirectory(cli)
add_subdirectory(pipelines)
add_subdirectory(regression)
add_subdirectory(install)
if(LUCENT_VIEWER)
  add_subdirectory(render_gpu)
  add_subdirectory(viewer)
endif()

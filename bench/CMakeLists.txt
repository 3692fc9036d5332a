# Google Benchmark binaries, one per module; bench/run.sh prints the figures we report.
# BenchSizes.h (point counts from LUCENT_BENCH_POINTS) is shared by all of them.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(index)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(pipelines)
add_subdirectory(render_cpu)
add_subdirectory(scene)
add_subdirectory(spbr)
if(LUCENT_VIEWER)
  add_subdirectory(render_gpu)
endif()

# Google Benchmark binaries, one per module; bench/run.sh prints the figures we report.
add_subdirectory(render_cpu)
add_subdirectory(scene)
add_subdirectory(index)
if(LUCENT_VIEWER)
  add_subdirectory(render_gpu)
endif()

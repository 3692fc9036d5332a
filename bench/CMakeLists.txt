# Google Benchmark binaries, one per module; bench/run.sh prints the figures we report.
add_subdirectory(io)
add_subdirectory(render_cpu)
add_subdirectory(scene)
add_subdirectory(index)

# Google Benchmark binaries, one per module; bench/run.sh prints the figures we report.
add_subdirectory(index)
add_subdirectory(io)
add_subdirectory(render_cpu)
add_subdirectory(scene)

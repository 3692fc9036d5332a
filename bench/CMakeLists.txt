# Google Benchmark binaries, one per module; bench/run.sh prints the figures we report.
add_subdirectory(io)

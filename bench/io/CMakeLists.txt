find_package(liblzf CONFIG REQUIRED)
# One binary for the module: every reader's throughput (ReaderBench.cpp, which has the
# main) and the PLY read/write figures at 1M and 10M points (PlyReaderBench.cpp).
add_executable(lucent_io_bench ReaderBench.cpp PlyReaderBench.cpp)
# E57Builder.h is shared with the E57 tests, so both build files the same way.
target_include_directories(lucent_io_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_link_libraries(lucent_io_bench PRIVATE lucent::io liblzf::liblzf benchmark::benchmark lucent_warnings lucent_opt)
# LAZ decode/encode points per second at 1 and 2 threads on a large generated file
# (bench/laz.sh makes it; the binary skips without LUCENT_LAZ_BENCH_SOURCE).
add_executable(lucent_laz_bench LazBench.cpp)
target_link_libraries(lucent_laz_bench PRIVATE lucent::io benchmark::benchmark OpenMP::OpenMP_CXX lucent_warnings lucent_opt)
# LAZ decode/encode speed beside npm laz-perf (bench/laz_vs_lazperf.sh runs both).
add_executable(lucent_laz_vs_lazperf_bench LazVsLazPerfBench.cpp)
target_include_directories(lucent_laz_vs_lazperf_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_link_libraries(lucent_laz_vs_lazperf_bench PRIVATE lucent::io OpenMP::OpenMP_CXX lucent_warnings lucent_opt)

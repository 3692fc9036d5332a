add_executable(lucent_io_bench PlyReaderBench.cpp)
target_link_libraries(lucent_io_bench PRIVATE lucent::io benchmark::benchmark_main lucent_warnings lucent_opt)

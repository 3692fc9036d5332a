add_executable(lucent_index_bench NormalEstimationBench.cpp)
target_link_libraries(lucent_index_bench PRIVATE lucent::index benchmark::benchmark OpenMP::OpenMP_CXX lucent_opt)

# The input generator for bench/normals_vs_peers.sh.
add_executable(lucent_make_scan_cloud MakeScanCloud.cpp)
target_link_libraries(lucent_make_scan_cloud PRIVATE lucent::io OpenMP::OpenMP_CXX lucent_warnings lucent_opt)

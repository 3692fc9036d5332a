add_executable(lucent_render_gpu_bench GlRendererBench.cpp)
target_link_libraries(lucent_render_gpu_bench PRIVATE lucent::render_gpu lucent::render_cpu lucent::scene PkgConfig::Epoxy
                      benchmark::benchmark OpenMP::OpenMP_CXX lucent_opt)

add_executable(lucent_render_cpu_bench StochasticRendererBench.cpp)
target_link_libraries(lucent_render_cpu_bench PRIVATE lucent::render_cpu benchmark::benchmark OpenMP::OpenMP_CXX lucent_opt)

# The real pass beside its ceiling on the same draws (bench/run.sh render).
add_executable(lucent_render_ceiling_bench CeilingBench.cpp CeilingPass.cpp)
target_link_libraries(lucent_render_ceiling_bench PRIVATE lucent::pipelines lucent::scene lucent::io fmt::fmt
  OpenMP::OpenMP_CXX lucent_warnings lucent_opt)

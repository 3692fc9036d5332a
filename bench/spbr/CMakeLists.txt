add_executable(lucent_prepare_bench PrepareBench.cpp)
target_link_libraries(lucent_prepare_bench PRIVATE lucent::spbr lucent::scene benchmark::benchmark OpenMP::OpenMP_CXX
  lucent_warnings lucent_opt)

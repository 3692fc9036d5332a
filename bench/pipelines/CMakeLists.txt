add_executable(lucent_prepare_stages_bench PrepareStagesBench.cpp)
target_link_libraries(lucent_prepare_stages_bench PRIVATE lucent::pipelines lucent::io fmt::fmt OpenMP::OpenMP_CXX
  lucent_warnings lucent_opt)

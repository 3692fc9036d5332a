add_executable(lucent_analysis_bench OrientationBench.cpp)
target_include_directories(lucent_analysis_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../index)
target_link_libraries(lucent_analysis_bench PRIVATE lucent::analysis lucent::index benchmark::benchmark OpenMP::OpenMP_CXX lucent_opt)

find_package(liblzf CONFIG REQUIRED)
add_executable(lucent_ply_bench PlyReaderBench.cpp)
target_link_libraries(lucent_ply_bench PRIVATE lucent::io benchmark::benchmark_main lucent_warnings lucent_opt)
add_executable(lucent_io_bench ReaderBench.cpp)
# E57Builder.h is shared with the E57 tests, so both build files the same way.
target_include_directories(lucent_io_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_link_libraries(lucent_io_bench PRIVATE lucent::io liblzf::liblzf benchmark::benchmark lucent_warnings lucent_opt)

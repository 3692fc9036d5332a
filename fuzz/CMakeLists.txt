# libFuzzer targets, built only with clang and -DLUCENT_BUILD_FUZZERS=ON (the top-level
# CMakeLists.txt then instruments every library with the fuzzer and sanitizers).
add_executable(lucent_ply_fuzz PlyReaderFuzz.cpp)
target_link_libraries(lucent_ply_fuzz PRIVATE lucent::io lucent_warnings)
target_link_options(lucent_ply_fuzz PRIVATE -fsanitize=fuzzer)

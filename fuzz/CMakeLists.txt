# fuzz_ply: the PLY reader straight from memory (ReadPlyBytes); dictionary ply.dict,
# seeds in corpus/.
add_executable(fuzz_ply PlyReaderFuzz.cpp)
target_link_libraries(fuzz_ply PRIVATE lucent::io lucent_warnings)
target_link_options(fuzz_ply PRIVATE -fsanitize=fuzzer)
# libFuzzer targets, one per reader: fuzz_las, fuzz_laz (the LAS reader on LAZ seeds), fuzz_pcd, fuzz_pts, fuzz_ptx, fuzz_xyz,
# fuzz_spbr, fuzz_e57. Needs clang (-DLUCENT_BUILD_FUZZERS=ON sets the sanitizer flags
# for the whole build, see the top CMakeLists.txt). scripts/fuzz.sh builds and runs them.
foreach(reader las laz pcd pts ptx xyz spbr e57)
  add_executable(fuzz_${reader} ReaderFuzzer.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE LUCENT_FUZZ_READER="${reader}")
  target_link_libraries(fuzz_${reader} PRIVATE lucent::io)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
# fuzz_photo: the --bg-image reader (PNG and JPEG) from memory; seeds written by scripts/fuzz.sh.
add_executable(fuzz_photo PhotoFuzz.cpp)
target_link_libraries(fuzz_photo PRIVATE lucent::io)
target_link_options(fuzz_photo PRIVATE -fsanitize=fuzzer)

# Hashes of a few small renders per platform: any unintended image change fails here.
lucent_add_test(regression SOURCES RenderHashTest.cpp LIBS lucent::pipelines lucent::scene fmt::fmt)
set(_platform "${CMAKE_SYSTEM_PROCESSOR}-${CMAKE_CXX_COMPILER_ID}${CMAKE_CXX_COMPILER_VERSION}-arch=${LUCENT_ARCH}")
target_compile_definitions(lucent_regression_tests PRIVATE
  LUCENT_RENDER_HASH_FILE="${CMAKE_CURRENT_SOURCE_DIR}/render_hashes.txt"
  LUCENT_RENDER_PLATFORM="${_platform}")

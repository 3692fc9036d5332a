# laz-perf (npm, pinned by package-lock.json), an independent LAZ decoder for the
# cross-checks: lazperf.Install puts it in the build folder (a fixture: it runs before
# the tests that use it), lazperf.DecodesTheSamples checks it against the references.
# Tests that decode with it run `node ${LUCENT_LAZPERF_DIR}/decode.js`.
set(LUCENT_LAZPERF_DIR "${CMAKE_CURRENT_BINARY_DIR}/install" CACHE INTERNAL "Where lazperf.Install puts laz-perf")
add_test(NAME lazperf.Install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${LUCENT_LAZPERF_DIR})
set_tests_properties(lazperf.Install PROPERTIES FIXTURES_SETUP lazperf SKIP_RETURN_CODE 77 TIMEOUT 400)
add_test(NAME lazperf.DecodesTheSamplesToTheirReferences
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_samples.sh ${LUCENT_LAZPERF_DIR} ${LUCENT_SHARED_DATA_DIR}/laz_samples)
set_tests_properties(lazperf.DecodesTheSamplesToTheirReferences PROPERTIES FIXTURES_REQUIRED lazperf SKIP_RETURN_CODE 77)

# Lucent-written LAZ decoded by laz-perf (the tests need the fixture above).
add_executable(lucent_lazperf_tests LazPerfCrossCheckTest.cpp)
target_include_directories(lucent_lazperf_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_link_libraries(lucent_lazperf_tests PRIVATE lucent::io GTest::gtest_main lucent_warnings lucent_opt)
target_compile_definitions(lucent_lazperf_tests PRIVATE LUCENT_SHARED_DATA_DIR="${LUCENT_SHARED_DATA_DIR}"
                           LUCENT_LAZPERF_DIR="${LUCENT_LAZPERF_DIR}")
gtest_discover_tests(lucent_lazperf_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES FIXTURES_REQUIRED lazperf)

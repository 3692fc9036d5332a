find_package(liblzf CONFIG REQUIRED)
lucent_add_test(io
  SOURCES AllocationProbe.cpp AtomicFileTest.cpp ImageFileTest.cpp PlyReaderErrorsTest.cpp PlyReaderTest.cpp
          PlyWriterTest.cpp ReadPointCloudTest.cpp RealDataTest.cpp
          E57ReaderTest.cpp LasReaderTest.cpp LyingHeadersTest.cpp PcdReaderTest.cpp SpbrReaderTest.cpp TextReadersTest.cpp
          LazCoderTest.cpp LazHostileTest.cpp LazRoundTripTest.cpp LazSamplesTest.cpp LayeredChunkTest.cpp
          LazFiles14Test.cpp LazFieldsTest.cpp StreamPointCloudTest.cpp PhotoFileTest.cpp PositionalIoTest.cpp
  LIBS lucent::io liblzf::liblzf OpenMP::OpenMP_CXX JPEG::JPEG)

# The CLI over the readers: convert round trips and info, on a real scan when present.
if(TARGET lucent AND EXISTS "${LUCENT_SHARED_DATA_DIR}/pdal_autzen/autzen_trim.las")
  add_test(NAME lucent_convert.RoundTripsLasThroughSpbrAndPly
           COMMAND ${CMAKE_COMMAND} -DLUCENT=$<TARGET_FILE:lucent> -DINPUT=${LUCENT_SHARED_DATA_DIR}/pdal_autzen/autzen_trim.las
                   -DPOINTS=110000 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/convert -P ${CMAKE_CURRENT_SOURCE_DIR}/ConvertRoundTrip.cmake)
endif()
function(lucent_io_cli_error name expect)
  add_test(NAME lucent_io_cli.${name}
           COMMAND ${CMAKE_COMMAND} -DLUCENT=$<TARGET_FILE:lucent> "-DARGS=${ARGN}" "-DEXPECT=${expect}"
                   -DWORKDIR=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${PROJECT_SOURCE_DIR}/tests/scene/ExpectCliError.cmake)
endfunction()
if(TARGET lucent)
  lucent_io_cli_error(ConvertRefusesToOverwriteItsInput "^lucent: not_las.las: output would overwrite the input not_las.las"
                      convert not_las.las -o not_las.las)
  # --strict stops at a text file's first malformed line (by default it is skipped).
  lucent_io_cli_error(StrictStopsAtTheFirstMalformedLine "^lucent: one_bad_line.xyz:3: expected 3 fields, got 2"
                      convert --strict one_bad_line.xyz -o strict_out.ply)
  lucent_io_cli_error(InfoNamesABrokenFile "^lucent: not_las.las: not a LAS file \\(no LASF signature\\)" info not_las.las)
endif()

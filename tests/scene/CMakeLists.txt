lucent_add_test(scene SOURCES SceneGeneratorTest.cpp SurfaceSamplerTest.cpp GenerateRoundTripTest.cpp
                LIBS lucent::scene lucent::io)

# `lucent generate` with bad options: one line on stderr and exit code 1.
function(lucent_generate_error name expect)
  add_test(NAME lucent_generate.${name}
           COMMAND ${CMAKE_COMMAND} -DLUCENT=$<TARGET_FILE:lucent> "-DARGS=${ARGN}" "-DEXPECT=${expect}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/ExpectCliError.cmake)
endfunction()
if(TARGET lucent)
  lucent_generate_error(RejectsAnUnknownScene "^lucent: unknown scene 'castle' \\(expected cube, building or plane\\)"
                        generate castle -o out.ply)
  lucent_generate_error(RejectsZeroPoints "^lucent: --points: must be a positive number of points, got 0"
                        generate cube -o out.ply --points 0)
  lucent_generate_error(RejectsNegativeNoise "^lucent: --noise: sigma must be >= 0 metres, got -0.1"
                        generate plane -o out.ply --noise=-0.1)
  lucent_generate_error(RejectsAnUnwritableExtension "^lucent: out.xyz: no point cloud writer"
                        generate plane -o out.xyz --points 10)
endif()

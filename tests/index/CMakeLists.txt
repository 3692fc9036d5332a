lucent_add_test(index
  SOURCES NeighbourGridTest.cpp SymmetricEigenTest.cpp NormalEstimationTest.cpp KthDistanceNearQueriesTest.cpp
  LIBS lucent::index lucent::io)

if(TARGET lucent)
  add_test(NAME lucent_normals.WritesNormalsAndCurvatureAndASummary
           COMMAND ${CMAKE_COMMAND} -DLUCENT=$<TARGET_FILE:lucent> -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/cli
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/NormalsCli.cmake)
  # Bad options: one line on stderr and exit code 1 (the script lives with the scene tests).
  function(lucent_normals_error name expect)
    add_test(NAME lucent_normals.${name}
             COMMAND ${CMAKE_COMMAND} -DLUCENT=$<TARGET_FILE:lucent> "-DARGS=${ARGN}" "-DEXPECT=${expect}"
                     -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${PROJECT_SOURCE_DIR}/tests/scene/ExpectCliError.cmake)
  endfunction()
  lucent_normals_error(RejectsRadiusWithKnn "^lucent: --radius and --knn exclude each other"
                       normals in.ply -o x.ply --radius 1 --knn 5)
  lucent_normals_error(RejectsANegativeRadius "^lucent: --radius: must be a positive length, got -1"
                       normals in.ply -o x.ply --radius=-1)
  lucent_normals_error(RejectsZeroKnn "^lucent: --knn: must be a positive number of points, got 0"
                       normals in.ply -o x.ply --knn 0)
  lucent_normals_error(RejectsMaxNnWithKnn "^lucent: --max-nn caps a radius neighbourhood"
                       normals in.ply -o x.ply --knn 8 --max-nn 4)
  lucent_normals_error(RejectsAMissingInput "^lucent: missing.ply: "
                       normals missing.ply -o x.ply)
  lucent_normals_error(RefusesToOverwriteItsInput "^lucent: in.ply: output would overwrite the input in.ply"
                       normals in.ply -o in.ply)
  set_tests_properties(lucent_normals.RejectsRadiusWithKnn lucent_normals.RejectsANegativeRadius
                       lucent_normals.RejectsZeroKnn lucent_normals.RejectsMaxNnWithKnn
                       lucent_normals.RefusesToOverwriteItsInput
                       PROPERTIES DEPENDS lucent_normals.WritesNormalsAndCurvatureAndASummary)
endif()

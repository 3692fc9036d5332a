# `lucent normals` end to end: generate a building, estimate its normals, and check the
# output's header and the summary. Usage:
#   cmake -DLUCENT=<exe> -DWORKDIR=<dir> -P NormalsCli.cmake
file(MAKE_DIRECTORY "${WORKDIR}")
execute_process(COMMAND "${LUCENT}" generate building -o in.ply --points 20000 WORKING_DIRECTORY "${WORKDIR}"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lucent generate failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${LUCENT}" normals in.ply -o out.ply --curvature --quiet WORKING_DIRECTORY "${WORKDIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lucent normals failed (${rc}): ${err}")
endif()
if(NOT out MATCHES "out.ply: 20000 points, radius [0-9.e-]+ \\(default: median distance to the 20th nearest neighbour\\)")
  message(FATAL_ERROR "unexpected summary: ${out}")
endif()
if(NOT out MATCHES "dropped 0 points with NaN/Inf coordinates")
  message(FATAL_ERROR "summary lacks the dropped count: ${out}")
endif()
file(READ "${WORKDIR}/out.ply" header LIMIT 400)
foreach(property "property float nx" "property float ny" "property float nz" "property float curvature"
                 "element vertex 20000" "format binary_little_endian")
  string(FIND "${header}" "${property}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "output header lacks '${property}': ${header}")
  endif()
endforeach()

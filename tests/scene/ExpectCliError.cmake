# Runs `lucent ARGS...` and checks that it fails with exit code 1 and prints exactly one
# line on stderr matching EXPECT. Usage:
#   cmake -DLUCENT=<exe> -DARGS="a;b" -DEXPECT=<regex> -DWORKDIR=<dir> -P ExpectCliError.cmake
file(MAKE_DIRECTORY "${WORKDIR}")
execute_process(COMMAND "${LUCENT}" ${ARGS} WORKING_DIRECTORY "${WORKDIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "expected exit code 1, got ${rc}; stderr: ${err}")
endif()
string(REGEX MATCHALL "\n" newlines "${err}")
list(LENGTH newlines lines)
if(NOT lines EQUAL 1)
  message(FATAL_ERROR "expected one line on stderr, got ${lines}: ${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "stderr '${err}' does not match '${EXPECT}'")
endif()

# lucent/Version.h: the version and the build options, for `lucent --version`, the
# Python module's __version__ and library callers.
set(_yes_no_ON yes)
set(_yes_no_OFF no)
set(_arch "${LUCENT_ARCH}")
if(NOT _arch OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_arch "${CMAKE_SYSTEM_PROCESSOR} (compiler default)")
endif()
set(LUCENT_BUILD_OPTIONS
    "viewer: ${_yes_no_${LUCENT_VIEWER}}, MPI: ${_yes_no_${LUCENT_WITH_MPI}}, Python: ${_yes_no_${LUCENT_PYTHON}}, arch: ${_arch}, library: shared (liblucent.so)")
configure_file(${CMAKE_CURRENT_LIST_DIR}/Version.h.in ${CMAKE_BINARY_DIR}/include/version/lucent/Version.h @ONLY)
add_library(lucent_version INTERFACE)
target_include_directories(lucent_version INTERFACE $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include/version>)

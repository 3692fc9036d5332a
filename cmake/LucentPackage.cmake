# `cpack -G DEB` in the build folder: lucent_VERSION_ARCH.deb, installed under /usr (the
# Python package in /usr/lib/python3/dist-packages), the shared-library dependencies
# found by dpkg-shlibdeps, numpy named by hand (the module imports it at run time).
set(CPACK_PACKAGE_NAME lucent)
set(CPACK_PACKAGE_VENDOR "Lucent")
set(CPACK_PACKAGE_CONTACT "Lucent developers <lucent@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Transparent, depth-correct rendering of scanned point clouds (SPBR)")
set(CPACK_PACKAGE_DESCRIPTION "The lucent command, the liblucent library and headers (CMake and pkg-config), the lucent Python module, man pages and bash completion.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(_depends "")
if(LUCENT_PYTHON)
  # The module is built for this interpreter's ABI (e.g. cpython-311).
  math(EXPR _next_minor "${Python_VERSION_MINOR} + 1")
  set(_depends "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${_next_minor}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${_depends}")
# Building against the headers needs Eigen (and a C++20 compiler with OpenMP).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev")
include(CPack)

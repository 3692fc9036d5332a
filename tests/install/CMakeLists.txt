# An install into a temporary prefix, used from outside (install_test.sh).
set(_pydir "")
if(LUCENT_PYTHON)
  set(_pydir ${LUCENT_PYTHON_INSTALL_DIR})
endif()
add_test(NAME install.prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} "${_pydir}")
set_tests_properties(install.prefix PROPERTIES TIMEOUT 600)

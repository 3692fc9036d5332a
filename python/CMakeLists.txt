# The Python package `lucent`: the extension module _lucent (a thin front end over the
# library, linked statically so the package needs no other Lucent file) and the pure
# Python package around it, laid out in build/python/lucent so that
# PYTHONPATH=build/python imports it from the build tree.
set(_package ${CMAKE_BINARY_DIR}/python/lucent)
pybind11_add_module(lucent_python MODULE NO_EXTRAS
  src/Module.cpp src/PyCloud.cpp src/Jobs.cpp src/RenderKeywords.cpp src/Functions.cpp)
set_target_properties(lucent_python PROPERTIES OUTPUT_NAME _lucent LIBRARY_OUTPUT_DIRECTORY ${_package})
target_link_libraries(lucent_python PRIVATE lucent::pipelines lucent::index lucent::io lucent::analysis
                      lucent::render_cpu lucent_version fmt::fmt lucent_warnings lucent_opt)
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(lucent/${file} ${_package}/${file} COPYONLY)
endforeach()

install(TARGETS lucent_python LIBRARY DESTINATION ${LUCENT_PYTHON_INSTALL_DIR}/lucent COMPONENT python)
install(FILES lucent/__init__.py lucent/__init__.pyi lucent/py.typed
        DESTINATION ${LUCENT_PYTHON_INSTALL_DIR}/lucent COMPONENT python)

if(LUCENT_BUILD_TESTS)
  # pytest with Debian's interpreter, on the package in the build tree.
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LUCENT_BIN=$<TARGET_FILE:lucent>;LUCENT_SOURCE_DIR=${CMAKE_SOURCE_DIR};LUCENT_SHARED_DATA_DIR=${LUCENT_SHARED_DATA_DIR}"
    TIMEOUT 600)
endif()

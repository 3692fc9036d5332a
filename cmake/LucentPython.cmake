# The Python module (python/): built when pybind11, the Python headers and numpy of the
# interpreter it is for are all present (AUTO), like the viewer. That interpreter is
# Debian's /usr/bin/python3 by default, not whatever `python3` is first on PATH.
set(LUCENT_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: ON, OFF or AUTO")
set_property(CACHE LUCENT_BUILD_PYTHON PROPERTY STRINGS ON OFF AUTO)
set(LUCENT_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
set(LUCENT_PYTHON OFF)
if(NOT LUCENT_BUILD_PYTHON STREQUAL "OFF")
  set(Python_EXECUTABLE ${LUCENT_PYTHON_EXECUTABLE})
  find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  set(_missing "")
  if(NOT Python_Interpreter_FOUND OR NOT Python_Development.Module_FOUND)
    list(APPEND _missing "python3-dev (for ${LUCENT_PYTHON_EXECUTABLE})")
  endif()
  if(NOT Python_NumPy_FOUND)
    list(APPEND _missing python3-numpy)
  endif()
  if(NOT pybind11_FOUND)
    list(APPEND _missing pybind11-dev)
  endif()
  if(_missing STREQUAL "")
    set(LUCENT_PYTHON ON)
  elseif(LUCENT_BUILD_PYTHON STREQUAL "AUTO")
    message(STATUS "Lucent: not building the Python module (missing: ${_missing})")
  else()
    message(FATAL_ERROR "LUCENT_BUILD_PYTHON=ON but missing: ${_missing}")
  endif()
endif()

if(LUCENT_PYTHON)
  # Where that interpreter looks for packages, relative to the install prefix: Debian's
  # own scheme (lib/python3/dist-packages, where python3-* packages go), so the .deb puts
  # the module in /usr/lib/python3/dist-packages. For a --prefix other than /usr, add
  # <prefix>/<this> to PYTHONPATH (or set it to e.g. lib/python3.11/dist-packages for /usr/local).
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import sysconfig as s; n = 'deb_system' if 'deb_system' in s.get_scheme_names() else s.get_default_scheme(); print(s.get_path('platlib', n, vars={'base': '/', 'platbase': '/'}).lstrip('/'))"
    OUTPUT_VARIABLE _pydir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _pyrc)
  if(NOT _pyrc EQUAL 0 OR _pydir STREQUAL "")
    set(_pydir lib/python3/dist-packages)
  endif()
  set(LUCENT_PYTHON_INSTALL_DIR ${_pydir} CACHE STRING "Install folder of the Python package, relative to the prefix")
endif()

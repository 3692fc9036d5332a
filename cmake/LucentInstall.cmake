# `cmake --install build --prefix P`: the lucent command, the library (one shared
# liblucent.so of every module but the viewer) with its headers, a CMake package
# (find_package(Lucent) -> Lucent::lucent), a pkg-config file, the Python package, man
# pages and bash completion. Same layout in the .deb (cmake/LucentPackage.cmake).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The modules a library caller gets (the viewer is the GLFW/ImGui window's, not API).
set(LUCENT_PUBLIC_MODULES core camera shading io index scene analysis spbr render_cpu pipelines)

# One shared library of the modules' static archives, taken whole (-fPIC is on for them).
# The CLI and the Python module keep linking the archives: nothing to find at run time.
file(WRITE ${CMAKE_BINARY_DIR}/lucent_library.cpp "// liblucent.so: the modules' archives, linked whole.\n")
add_library(lucent_library SHARED ${CMAKE_BINARY_DIR}/lucent_library.cpp)
set(_archives "")
foreach(module ${LUCENT_PUBLIC_MODULES})
  list(APPEND _archives lucent_${module})
endforeach()
target_link_libraries(lucent_library PRIVATE -Wl,--whole-archive ${_archives} -Wl,--no-whole-archive)
# What the headers need: Eigen (everywhere) and OpenMP (core/RadixSort.h).
target_link_libraries(lucent_library INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
target_include_directories(lucent_library INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lucent_library INTERFACE cxx_std_20)
set_target_properties(lucent_library PROPERTIES OUTPUT_NAME lucent EXPORT_NAME lucent
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(Lucent::lucent ALIAS lucent_library)

install(TARGETS lucent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS lucent_library EXPORT LucentTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(module ${LUCENT_PUBLIC_MODULES})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/lucent/${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lucent/${module}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${CMAKE_BINARY_DIR}/include/version/lucent/Version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lucent)

set(_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/Lucent)
install(EXPORT LucentTargets NAMESPACE Lucent:: DESTINATION ${_cmakedir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/LucentConfig.cmake.in ${CMAKE_BINARY_DIR}/LucentConfig.cmake
                              INSTALL_DESTINATION ${_cmakedir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/LucentConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/LucentConfig.cmake ${CMAKE_BINARY_DIR}/LucentConfigVersion.cmake DESTINATION ${_cmakedir})

# Relocatable: the prefix is found from where the .pc file lies (cmake --install --prefix).
file(RELATIVE_PATH LUCENT_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(${CMAKE_CURRENT_LIST_DIR}/lucent.pc.in ${CMAKE_BINARY_DIR}/lucent.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/lucent.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Man pages made from the CLI's own --help by help2man (when installed): lucent(1) and
# lucent-SUBCOMMAND(1) for each subcommand.
find_program(HELP2MAN help2man)
set(LUCENT_SUBCOMMANDS generate info convert normals planes render view)
if(HELP2MAN)
  set(_pages "")
  set(_mandir ${CMAKE_BINARY_DIR}/man)
  foreach(sub "" ${LUCENT_SUBCOMMANDS})
    if(sub STREQUAL "")
      set(_page ${_mandir}/lucent.1)
    else()
      set(_page ${_mandir}/lucent-${sub}.1)
    endif()
    add_custom_command(OUTPUT ${_page}
      COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${HELP2MAN} -DLUCENT=$<TARGET_FILE:lucent> -DSUB=${sub} -DOUT=${_page}
              -P ${CMAKE_CURRENT_LIST_DIR}/ManPage.cmake
      DEPENDS lucent ${CMAKE_CURRENT_LIST_DIR}/ManPage.cmake VERBATIM)
    list(APPEND _pages ${_page})
  endforeach()
  add_custom_target(lucent_man ALL DEPENDS ${_pages})
  install(FILES ${_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "Lucent: no man pages (help2man not found)")
endif()

install(FILES ${PROJECT_SOURCE_DIR}/scripts/lucent-completion.bash RENAME lucent
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

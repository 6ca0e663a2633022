# The installed SDK: cmake --install build --prefix P gives
#   P/bin/zmpctl, P/lib/libzmpctl_core.so, P/lib/zmpctl/zmpctl_<plugin>.so (the plugins),
#   P/include/zmpctl/ (SDK headers only; host headers stay in the source tree),
#   P/share/zmpctl/configs/ (robots, scenarios), P/share/zmpctl/schemas/ (plugin parameter schemas),
#   P/lib/cmake/zmpctl/ (zmpctlConfig.cmake, zmpctlConfigVersion.cmake, targets, zmpctl_add_plugin).
include(CMakePackageConfigHelpers)
install(TARGETS zmpctl_core EXPORT zmpctlTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/zmpctl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN host EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/include/zmpctl/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/zmpctl)
install(TARGETS zmpctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/zmpctl/configs)
set(zmpctl_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/zmpctl)
install(EXPORT zmpctlTargets NAMESPACE zmpctl:: DESTINATION ${zmpctl_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/zmpctlConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/zmpctlConfig.cmake
  INSTALL_DESTINATION ${zmpctl_cmake_dir}
  PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/zmpctlConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/zmpctlConfig.cmake ${PROJECT_BINARY_DIR}/cmake/zmpctlConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/ZmpctlAddPlugin.cmake DESTINATION ${zmpctl_cmake_dir})
# The parameter schema of every plugin, as `zmpctl plugins --schemas DIR` writes them.
install(CODE "
  execute_process(COMMAND \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/zmpctl\" plugins --schemas
                          \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/zmpctl/schemas\"
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR \"zmpctl plugins --schemas failed (\${rc})\")
  endif()")

# zmpctl_add_plugin(<name> KIND <law|estimator|interpolator|backend> SOURCES <src>...
#                   [LIBS <lib>...] [OUTPUT_DIR <dir>] [NO_WARNINGS])
#
# Builds the plugin library zmpctl_<name>.so (a CMake MODULE) that exports only the extern "C"
# ABI symbols of zmpctl/plugin.hpp, linked against zmpctl::core. Installed with the zmpctl
# package: an out-of-tree project calls it after find_package(zmpctl 1 REQUIRED). The library
# goes to OUTPUT_DIR (default: ${CMAKE_BINARY_DIR}/zmpctl_plugins out of tree, the build's
# lib/zmpctl in tree); put that folder on ZMPCTL_PLUGIN_PATH, or install the target: it goes to
# ${CMAKE_INSTALL_LIBDIR}/zmpctl. KIND is checked at compile time against the interface the
# plugin's ZMPCTL_PLUGIN(...) line implements.
include_guard(GLOBAL)
include(GNUInstallDirs)

function(zmpctl_add_plugin name)
  cmake_parse_arguments(ARG "NO_WARNINGS" "KIND;OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "zmpctl_add_plugin(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  set(kinds law estimator interpolator backend)
  if(NOT ARG_KIND IN_LIST kinds)
    message(FATAL_ERROR "zmpctl_add_plugin(${name}): KIND must be one of ${kinds}, got '${ARG_KIND}'")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "zmpctl_add_plugin(${name}): no SOURCES")
  endif()
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "zmpctl_add_plugin(${name}): a plugin name is lower case letters, digits and _")
  endif()
  if(NOT ARG_OUTPUT_DIR)
    if(DEFINED ZMPCTL_PLUGIN_OUTPUT_DIR)
      set(ARG_OUTPUT_DIR ${ZMPCTL_PLUGIN_OUTPUT_DIR})
    else()
      set(ARG_OUTPUT_DIR ${CMAKE_BINARY_DIR}/zmpctl_plugins)
    endif()
  endif()
  set(target zmpctl_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME zmpctl_${name}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIR}
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/..")
  target_compile_definitions(${target} PRIVATE ZMPCTL_PLUGIN_KIND_${ARG_KIND}=1)
  target_link_libraries(${target} PRIVATE zmpctl::core ${ARG_LIBS})
  target_link_options(${target} PRIVATE -Wl,--no-undefined)
  if(NOT ARG_NO_WARNINGS AND COMMAND zmpctl_warnings)
    zmpctl_warnings(${target})
  endif()
  set_property(GLOBAL APPEND PROPERTY ZMPCTL_PLUGIN_TARGETS ${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/zmpctl)
endfunction()

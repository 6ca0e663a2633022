# zmpctl_add_plugin(<name> SOURCES <src>... [LIBS <lib>...] [OUTPUT_DIR <dir>] [NO_WERROR])
# Builds zmpctl_<name>.so as a MODULE exporting only the extern "C" ABI symbols.
function(zmpctl_add_plugin name)
  cmake_parse_arguments(ARG "NO_WARNINGS" "OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  set(target zmpctl_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR ${ZMPCTL_PLUGIN_OUTPUT_DIR})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME zmpctl_${name}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/..;$ORIGIN/../lib;${PROJECT_BINARY_DIR}/lib"
    INSTALL_RPATH "$ORIGIN/..")
  target_link_libraries(${target} PRIVATE zmpctl::core nlohmann_json::nlohmann_json ${ARG_LIBS})
  target_link_options(${target} PRIVATE -Wl,--no-undefined)
  if(NOT ARG_NO_WARNINGS)
    zmpctl_warnings(${target})
  endif()
  set_property(GLOBAL APPEND PROPERTY ZMPCTL_PLUGIN_TARGETS ${target})
  install(TARGETS ${target} LIBRARY DESTINATION lib/zmpctl)
endfunction()

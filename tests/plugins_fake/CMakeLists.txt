# Test-fixture backends for the compare and runner tests, built into
# ${PROJECT_BINARY_DIR}/tests/fake_plugins (ZMPCTL_FAKE_PLUGIN_DIR in the test environment; a
# test puts it on ZMPCTL_PLUGIN_PATH to select them). Not built with zmpctl_add_plugin(): they
# must never be installed or found on the default plugin path.
set(ZMPCTL_FAKE_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/fake_plugins)
add_library(zmpctl_fake_backend MODULE fake_backend.cpp)
set_target_properties(zmpctl_fake_backend PROPERTIES
  PREFIX ""
  OUTPUT_NAME zmpctl_fake
  LIBRARY_OUTPUT_DIRECTORY ${ZMPCTL_FAKE_PLUGIN_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  BUILD_RPATH "${PROJECT_BINARY_DIR}/lib")
target_link_libraries(zmpctl_fake_backend PRIVATE zmpctl::core nlohmann_json::nlohmann_json)
target_link_options(zmpctl_fake_backend PRIVATE -Wl,--no-undefined)
zmpctl_warnings(zmpctl_fake_backend)

# The e2e tests spawn zmpctl with this directory on ZMPCTL_PLUGIN_PATH; the target of the
# test executable is defined later in the parent directory, hence the deferred call.
function(zmpctl_fake_plugins_attach)
  if(TARGET zmpctl-e2e-tests)
    add_dependencies(zmpctl-e2e-tests zmpctl_fake_backend)
  endif()
endfunction()
get_directory_property(zmpctl_tests_dir PARENT_DIRECTORY)
cmake_language(DEFER DIRECTORY ${zmpctl_tests_dir} CALL zmpctl_fake_plugins_attach)

# Plugin libraries for the loader tests (tests/unit/test_plugin_loader.cpp), built into
# ${PROJECT_BINARY_DIR}/tests/broken_plugins (ZMPCTL_BROKEN_PLUGIN_DIR in the test
# environment): one good plugin (test_ok), one whose constructor throws, one library per
# way a handshake can fail, and files that are not shared libraries at all.
#
# Not built with zmpctl_add_plugin(): that helper installs its target into lib/zmpctl and
# records it in ZMPCTL_PLUGIN_TARGETS, and these must never be installed or mistaken for
# real plugins. They include the zmpctl headers but link no zmpctl library, so they build
# even while libzmpctl_core does not. -fno-gnu-unique keeps them unloadable by dlclose (a
# STB_GNU_UNIQUE symbol would make glibc pin the library), which the lifetime test relies on.
set(ZMPCTL_BROKEN_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/broken_plugins)
file(MAKE_DIRECTORY ${ZMPCTL_BROKEN_PLUGIN_DIR})
add_custom_target(zmpctl_broken_plugins)

# zmpctl_broken_plugin(<name> <source> [ALLOW_UNDEFINED]) → broken_plugins/zmpctl_<name>.so
function(zmpctl_broken_plugin name source)
  cmake_parse_arguments(ARG "ALLOW_UNDEFINED" "" "" ${ARGN})
  set(target zmpctl_broken_${name})
  add_library(${target} MODULE ${source})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME zmpctl_${name}
    LIBRARY_OUTPUT_DIRECTORY ${ZMPCTL_BROKEN_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_BINARY_DIR}/include)
  target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen)
  target_compile_options(${target} PRIVATE -fno-gnu-unique)
  if(NOT ARG_ALLOW_UNDEFINED)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  zmpctl_warnings(${target})
  add_dependencies(zmpctl_broken_plugins ${target})
endfunction()

zmpctl_broken_plugin(test_ok test_ok.cpp)                  # good law "test_ok"
zmpctl_broken_plugin(ctor_throws ctor_throws.cpp)          # good handshake, create fails
zmpctl_broken_plugin(abi_mismatch abi_mismatch.cpp)        # zmpctl_plugin_abi_version() = 99
zmpctl_broken_plugin(missing_create missing_create.cpp)    # no zmpctl_plugin_create
zmpctl_broken_plugin(descriptor_abi descriptor_abi.cpp)    # descriptor abi_version = host + 1
zmpctl_broken_plugin(descriptor_size descriptor_size.cpp)  # descriptor_size = 24
zmpctl_broken_plugin(bad_schema bad_schema.cpp)            # params_schema not JSON
zmpctl_broken_plugin(schema_not_object schema_not_object.cpp)  # params_schema an array
zmpctl_broken_plugin(invalid_schema invalid_schema.cpp)    # JSON, but not a JSON Schema
zmpctl_broken_plugin(unknown_kind unknown_kind.cpp)        # kind "controller"
zmpctl_broken_plugin(bad_capabilities bad_capabilities.cpp)  # capabilities ["torque", 2]
zmpctl_broken_plugin(no_symbols no_symbols.cpp)            # a library without ABI symbols
zmpctl_broken_plugin(undefined_symbol undefined_symbol.cpp ALLOW_UNDEFINED)  # unresolvable
zmpctl_broken_plugin(old_sdk old_sdk.cpp)                  # ABI-4 plugin: no zmpctl_plugin_abi
# The ABI info disagrees with the host's in one field each (abi_info_mismatch.cpp).
foreach(pair "sdk_major;1" "sdk_minor;2" "interface_hash;3" "abi_tag;4" "type_size;5")
  list(GET pair 0 case)
  list(GET pair 1 number)
  zmpctl_broken_plugin(abi_${case} abi_info_mismatch.cpp)
  target_compile_definitions(zmpctl_broken_abi_${case} PRIVATE ZMPCTL_TEST_MISMATCH=${number})
endforeach()
# A real compile-flag mismatch: libstdc++ debug containers (tag and BackendInfo's size differ).
zmpctl_broken_plugin(glibcxx_debug glibcxx_debug.cpp)
target_compile_definitions(zmpctl_broken_glibcxx_debug PRIVATE _GLIBCXX_DEBUG)

# Files that are not ELF at all, and files the scan must ignore (wrong name pattern).
configure_file(not_a_plugin.txt ${ZMPCTL_BROKEN_PLUGIN_DIR}/zmpctl_not_a_plugin.so COPYONLY)
configure_file(ignored.txt ${ZMPCTL_BROKEN_PLUGIN_DIR}/libzmpctl_ignored.so COPYONLY)
configure_file(ignored.txt ${ZMPCTL_BROKEN_PLUGIN_DIR}/zmpctl_ignored.so.txt COPYONLY)
configure_file(ignored.txt ${ZMPCTL_BROKEN_PLUGIN_DIR}/zmpctl_.so COPYONLY)

# The unit tests load these at run time, so a targeted build of the test executable must
# build them too. That target is defined later in the parent directory (tests/), hence the
# call deferred to the end of the parent.
function(zmpctl_broken_plugins_attach)
  if(TARGET zmpctl-unit-tests)
    add_dependencies(zmpctl-unit-tests zmpctl_broken_plugins)
  endif()
endfunction()
get_directory_property(zmpctl_tests_dir PARENT_DIRECTORY)
cmake_language(DEFER DIRECTORY ${zmpctl_tests_dir} CALL zmpctl_broken_plugins_attach)

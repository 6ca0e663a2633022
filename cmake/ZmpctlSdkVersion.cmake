# zmpctl/version.hpp (installed with the SDK): the SDK version and the interface hash, a SHA-256
# over the SDK headers with comments and white space removed. A plugin carries both
# (zmpctl_plugin_abi()), and the host refuses a plugin whose hash differs: any change to an
# interface, a crossing value type or the descriptor is caught without a hand-bumped number.
# Generated at build time by cmake/ZmpctlSdkHash.cmake whenever an SDK header changes; every
# target that compiles against the SDK depends on zmpctl_sdk_version.
file(GLOB_RECURSE ZMPCTL_SDK_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/include/zmpctl/*.hpp)
list(FILTER ZMPCTL_SDK_HEADERS EXCLUDE REGEX "/zmpctl/host/")
list(SORT ZMPCTL_SDK_HEADERS)
set(ZMPCTL_VERSION_HPP ${PROJECT_BINARY_DIR}/include/zmpctl/version.hpp)
add_custom_command(OUTPUT ${ZMPCTL_VERSION_HPP}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${ZMPCTL_VERSION_HPP}
          -DVERSION=${PROJECT_VERSION} -DMAJOR=${PROJECT_VERSION_MAJOR} -DMINOR=${PROJECT_VERSION_MINOR}
          -DPATCH=${PROJECT_VERSION_PATCH} -P ${PROJECT_SOURCE_DIR}/cmake/ZmpctlSdkHash.cmake
  DEPENDS ${ZMPCTL_SDK_HEADERS} ${PROJECT_SOURCE_DIR}/cmake/ZmpctlSdkHash.cmake ${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
  COMMENT "zmpctl: SDK interface hash")
add_custom_target(zmpctl_sdk_version DEPENDS ${ZMPCTL_VERSION_HPP})

# Generates zmpctl/version.hpp (installed with the SDK): the SDK version and the interface hash,
# a SHA-256 over the SDK headers with comments and white space removed. A plugin carries both
# (zmpctl_plugin_abi()), and the host refuses a plugin whose hash differs: any change to an
# interface, a crossing value type or the descriptor is caught without a hand-bumped number.
file(GLOB_RECURSE zmpctl_sdk_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/include/zmpctl/*.hpp)
list(FILTER zmpctl_sdk_headers EXCLUDE REGEX "/zmpctl/host/")
list(SORT zmpctl_sdk_headers)
set(zmpctl_sdk_text "")
foreach(header ${zmpctl_sdk_headers})
  file(READ ${header} text)
  string(REGEX REPLACE "//[^\n]*" "" text "${text}")
  string(REGEX REPLACE "[ \t\r\n]+" "" text "${text}")
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/core/include ${header})
  string(APPEND zmpctl_sdk_text "${rel}:${text}\n")
endforeach()
string(SHA256 ZMPCTL_INTERFACE_HASH "${zmpctl_sdk_text}")
string(SUBSTRING ${ZMPCTL_INTERFACE_HASH} 0 16 ZMPCTL_INTERFACE_HASH)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/zmpctl/version.hpp @ONLY)
message(STATUS "zmpctl: SDK ${PROJECT_VERSION}, interface hash ${ZMPCTL_INTERFACE_HASH}")

# zmpctl_plugin_common: header-only helpers the interpolator plugins share (the piecewise
# segment profile). Internal: not part of the installed SDK.
add_library(zmpctl_plugin_common INTERFACE)
target_include_directories(zmpctl_plugin_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

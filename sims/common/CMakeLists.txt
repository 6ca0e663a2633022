# zmpctl_sim_common: header-only helpers the simulated backends share (per-tick conversions,
# welded load-cell split, environment checks). Internal: not part of the installed SDK.
add_library(zmpctl_sim_common INTERFACE)
target_include_directories(zmpctl_sim_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

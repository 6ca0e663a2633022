zmpctl_add_plugin(linear SOURCES interp_linear.cpp)

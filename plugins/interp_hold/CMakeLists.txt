zmpctl_add_plugin(hold SOURCES interp_hold.cpp)

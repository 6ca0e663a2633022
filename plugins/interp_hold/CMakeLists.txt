zmpctl_add_plugin(hold KIND interpolator SOURCES interp_hold.cpp)

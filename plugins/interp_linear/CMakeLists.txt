zmpctl_add_plugin(linear KIND interpolator SOURCES interp_linear.cpp LIBS zmpctl_plugin_common)

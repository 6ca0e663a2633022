zmpctl_add_plugin(landed_load KIND law SOURCES law_landed_load.cpp)

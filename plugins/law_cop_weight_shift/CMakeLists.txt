zmpctl_add_plugin(cop_weight_shift KIND law SOURCES law_cop_weight_shift.cpp)

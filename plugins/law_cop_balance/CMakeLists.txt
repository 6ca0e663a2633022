zmpctl_add_plugin(cop_balance KIND law SOURCES law_cop_balance.cpp LIBS zmpctl_law_math)

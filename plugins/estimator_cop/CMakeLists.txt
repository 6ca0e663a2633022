zmpctl_add_plugin(cop_estimator KIND estimator SOURCES estimator_cop.cpp)

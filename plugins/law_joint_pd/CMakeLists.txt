zmpctl_add_plugin(joint_pd SOURCES law_joint_pd.cpp)

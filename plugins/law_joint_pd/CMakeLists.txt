zmpctl_add_plugin(joint_pd KIND law SOURCES law_joint_pd.cpp)

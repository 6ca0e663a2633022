zmpctl_add_plugin(joint_position KIND law SOURCES law_joint_position.cpp)

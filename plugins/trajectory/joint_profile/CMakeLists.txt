vsnet_add_plugin(joint_profile KIND trajectory SOURCES joint_profile.cpp)

vsnet_add_plugin(joint_track KIND guidance SOURCES joint_track.cpp)

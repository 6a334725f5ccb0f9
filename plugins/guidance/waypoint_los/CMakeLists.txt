vsnet_add_plugin(waypoint_los KIND guidance SOURCES waypoint_los.cpp)

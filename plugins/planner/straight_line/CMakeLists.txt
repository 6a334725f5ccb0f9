vsnet_add_plugin(straight_line KIND planner SOURCES straight_line.cpp)

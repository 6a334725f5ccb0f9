vsnet_add_plugin(rrt_connect KIND planner SOURCES rrt_connect_planner.cpp rrt_connect_plugin.cpp)

vsnet_add_plugin(rrt_connect KIND planner SOURCES rrt_connect_planner.cpp)

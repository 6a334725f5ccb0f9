vsnet_add_plugin(edt_astar KIND planner SOURCES edt_astar.cpp)

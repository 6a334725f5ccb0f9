vsnet_add_plugin(los KIND guidance SOURCES los.cpp)

vsnet_add_plugin(pursuit KIND guidance SOURCES pursuit.cpp)

vsnet_add_plugin(dls KIND controller SOURCES dls.cpp)

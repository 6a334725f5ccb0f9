vsnet_add_plugin(polyline KIND trajectory SOURCES polyline.cpp)

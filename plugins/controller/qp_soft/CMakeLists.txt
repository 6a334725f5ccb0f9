vsnet_add_plugin(qp_soft KIND controller SOURCES qp_soft.cpp)

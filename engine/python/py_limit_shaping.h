#pragma once
// The engine's limit shaping (vsnet/model/limit_shaping.h) for controllers
// written in Python: vsnet.joint_boxes(state) and vsnet.shape_command(dq,
// state). The arithmetic is the engine's own, called joint by joint, so a
// Python controller shaped here gets bit for bit the box the C++ dls and
// jacobian_transpose plugins compute.

#include <pybind11/pybind11.h>

namespace vsnet::python {

void bind_limit_shaping(pybind11::module_& m);

}  // namespace vsnet::python

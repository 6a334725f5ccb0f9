#include "py_limit_shaping.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "vsnet/model/limit_shaping.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace vsnet::python {
namespace {

// What the shaping reads of a robot state: any object with q, dq_cmd_prev,
// dq_cmd_prevprev, dt and limits (lower, upper, velocity, acceleration,
// jerk), so a vsnet.RobotState works and so does a hand-made one.
struct ShapingInput {
  Eigen::VectorXd q, prev, prevprev;  // [rad], [rad/s], [rad/s]
  double dt = 0.0;                    // [s]
  std::vector<JointLimits> limits;
};

Eigen::VectorXd vector_attr(const py::handle& obj, const char* name, Eigen::Index n, const std::string& owner) {
  if (!py::hasattr(obj, name)) throw py::type_error(owner + " has no attribute '" + name + "'");
  Eigen::VectorXd v;
  try {
    v = obj.attr(name).cast<Eigen::VectorXd>();
  } catch (const py::cast_error&) {
    throw py::type_error(owner + "." + name + ": expected a 1-D array of numbers");
  }
  if (n >= 0 && v.size() != n)
    throw py::value_error(owner + "." + name + ": expected " + std::to_string(n) + " entries (one per joint), got " +
                          std::to_string(v.size()));
  return v;
}

ShapingInput read_state(const py::handle& state) {
  ShapingInput in;
  in.q = vector_attr(state, "q", -1, "state");
  const Eigen::Index n = in.q.size();
  in.prev = vector_attr(state, "dq_cmd_prev", n, "state");
  in.prevprev = vector_attr(state, "dq_cmd_prevprev", n, "state");
  if (!py::hasattr(state, "dt")) throw py::type_error("state has no attribute 'dt'");
  in.dt = state.attr("dt").cast<double>();
  if (!(in.dt > 0.0) || !std::isfinite(in.dt))
    throw py::value_error("state.dt: expected a finite control period > 0 s, got " + std::to_string(in.dt));
  if (!(in.q.allFinite() && in.prev.allFinite() && in.prevprev.allFinite()))
    throw py::value_error("state: q, dq_cmd_prev and dq_cmd_prevprev must be finite");
  if (!py::hasattr(state, "limits")) throw py::type_error("state has no attribute 'limits'");
  const py::object lim = state.attr("limits");
  const Eigen::VectorXd lower = vector_attr(lim, "lower", n, "state.limits");
  const Eigen::VectorXd upper = vector_attr(lim, "upper", n, "state.limits");
  const Eigen::VectorXd velocity = vector_attr(lim, "velocity", n, "state.limits");
  const Eigen::VectorXd acceleration = vector_attr(lim, "acceleration", n, "state.limits");
  const Eigen::VectorXd jerk = vector_attr(lim, "jerk", n, "state.limits");
  in.limits.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    JointLimits& l = in.limits[static_cast<std::size_t>(i)];
    l.lower = lower[i];
    l.upper = upper[i];
    l.velocity = velocity[i];
    l.acceleration = acceleration[i];
    l.jerk = jerk[i];
  }
  return in;
}

void check_margins(double margin, double position_margin) {
  // the plugins' own ranges (params::kMargin, params::position_margin)
  if (!(margin >= 0.01 && margin <= 1.0))
    throw py::value_error("margin: expected a fraction of the limits in [0.01, 1], got " + std::to_string(margin));
  if (!(position_margin >= 0.0) || !std::isfinite(position_margin))
    throw py::value_error("position_margin: expected a distance >= 0 rad, got " + std::to_string(position_margin));
}

// The box of every joint's next command, as the dls and jacobian_transpose
// plugins build it: the room to each position limit with position_margin
// taken off, then joint_box at `margin`.
std::vector<JointBox> boxes_of(const ShapingInput& in, double margin, double position_margin) {
  std::vector<JointBox> out;
  out.reserve(in.limits.size());
  for (std::size_t i = 0; i < in.limits.size(); ++i) {
    const JointLimits& lim = in.limits[i];
    const auto k = static_cast<Eigen::Index>(i);
    out.push_back(joint_box(lim, lim.upper - position_margin - in.q[k], in.q[k] - (lim.lower + position_margin),
                            in.prev[k], in.prevprev[k], in.dt, margin));
  }
  return out;
}

// The largest s <= 1 with |s x_i| <= bound_i for every joint: scaling a
// vector by it keeps its direction (the tool's, for a resolved-rate law).
double uniform_scale(const Eigen::VectorXd& x, const Eigen::VectorXd& bound) {
  double scale = 1.0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::abs(x[i]) > bound[i]) scale = std::min(scale, bound[i] / std::abs(x[i]));
  return scale;
}

// Before the per-joint box: the velocity, then the change from the previous
// command, each scaled as a whole vector at `margin` of the limits, in the
// dls plugin's order, so a start from rest ramps every joint together and the
// tool keeps the commanded direction while the box alone would bend it.
Eigen::VectorXd keep_direction(Eigen::VectorXd dq, const ShapingInput& in, double margin) {
  const auto n = dq.size();
  Eigen::VectorXd velocity(n), change_bound(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    velocity[i] = margin * in.limits[static_cast<std::size_t>(i)].velocity;
    change_bound[i] = margin * in.limits[static_cast<std::size_t>(i)].acceleration * in.dt;
  }
  dq *= uniform_scale(dq, velocity);
  const Eigen::VectorXd change = dq - in.prev;
  return in.prev + uniform_scale(change, change_bound) * change;
}

py::array_t<bool> bool_array(const std::vector<JointBox>& boxes, bool JointBox::*flag) {
  py::array_t<bool> out(static_cast<py::ssize_t>(boxes.size()));
  bool* o = out.mutable_data();
  for (const JointBox& b : boxes) *o++ = b.*flag;
  return out;
}

Eigen::VectorXd bound_vector(const std::vector<JointBox>& boxes, CommandInterval JointBox::*part, bool upper) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(boxes.size()));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const CommandInterval& c = boxes[i].*part;
    out[static_cast<Eigen::Index>(i)] = upper ? c.hi : c.lo;
  }
  return out;
}

py::dict boxes_dict(const std::vector<JointBox>& boxes) {
  return py::dict("lo"_a = bound_vector(boxes, &JointBox::box, false),
                  "hi"_a = bound_vector(boxes, &JointBox::box, true),
                  "safe_lo"_a = bound_vector(boxes, &JointBox::safe, false),
                  "safe_hi"_a = bound_vector(boxes, &JointBox::safe, true),
                  "braking_up"_a = bool_array(boxes, &JointBox::braking_up),
                  "braking_down"_a = bool_array(boxes, &JointBox::braking_down),
                  "reserve_used"_a = bool_array(boxes, &JointBox::reserve_used),
                  "jerk_conflict"_a = bool_array(boxes, &JointBox::jerk_conflict));
}

Eigen::VectorXd shape_command(const Eigen::VectorXd& dq, const py::object& state, double margin,
                              double position_margin, bool keep_dir) {
  check_margins(margin, position_margin);
  const ShapingInput in = read_state(state);
  if (dq.size() != in.q.size())
    throw py::value_error("dq: expected " + std::to_string(in.q.size()) + " entries (one per joint), got " +
                          std::to_string(dq.size()));
  if (!dq.allFinite()) throw py::value_error("dq: the command is not finite");
  const Eigen::VectorXd wanted = keep_dir ? keep_direction(dq, in, margin) : dq;
  const std::vector<JointBox> boxes = boxes_of(in, margin, position_margin);
  Eigen::VectorXd out(dq.size());
  for (Eigen::Index i = 0; i < dq.size(); ++i) out[i] = boxes[static_cast<std::size_t>(i)].box.clamp(wanted[i]);
  return out;
}

}  // namespace

void bind_limit_shaping(py::module_& m) {
  m.def(
      "joint_boxes",
      [](const py::object& state, double margin, double position_margin) {
        check_margins(margin, position_margin);
        return boxes_dict(boxes_of(read_state(state), margin, position_margin));
      },
      "state"_a, "margin"_a = 0.95, "position_margin"_a = 0.005,
      "The box [lo, hi] [rad/s] each joint's next command must lie in to keep the velocity,\n"
      "acceleration, jerk and position limits (engine/model/limit_shaping.h, joint_box), as a dict of\n"
      "arrays: lo, hi (the box), safe_lo, safe_hi (its velocity and position part), braking_up,\n"
      "braking_down, reserve_used, jerk_conflict (per joint).");
  m.def("shape_command", &shape_command, "dq"_a, "state"_a, "margin"_a = 0.95, "position_margin"_a = 0.005,
        "keep_direction"_a = true,
        "dq [rad/s] shaped to the robot's limits: with keep_direction, the velocity and then the change\n"
        "from the previous command scaled as whole vectors (the dls plugin's order), then every joint\n"
        "clamped into its joint_boxes box.");
}

}  // namespace vsnet::python

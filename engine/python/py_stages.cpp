#include "py_stages.h"

#include <stdexcept>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "vsnet/runner/simulation.h"

namespace vsnet::python {

Limits make_limits(const std::vector<JointLimits>& limits) {
  const auto n = static_cast<Eigen::Index>(limits.size());
  Limits out;
  for (Eigen::VectorXd* v : {&out.lower, &out.upper, &out.velocity, &out.acceleration, &out.jerk, &out.effort})
    v->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimits& l = limits[static_cast<std::size_t>(i)];
    out.lower[i] = l.lower;
    out.upper[i] = l.upper;
    out.velocity[i] = l.velocity;
    out.acceleration[i] = l.acceleration;
    out.jerk[i] = l.jerk;
    out.effort[i] = l.effort;
  }
  return out;
}

PluginStamp stamp_of(const py::object& stage) {
  std::string name;
  if (py::hasattr(stage, "name") && !stage.attr("name").is_none()) {
    name = py::str(stage.attr("name"));
  } else if (py::hasattr(stage, "__name__")) {
    name = py::str(stage.attr("__name__"));  // a function
  } else {
    name = py::str(py::type::of(stage).attr("__name__"));
  }
  std::string version = "0";
  if (py::hasattr(stage, "version") && !stage.attr("version").is_none()) version = py::str(stage.attr("version"));
  return {"python:" + name, version};
}

std::string describe(py::error_already_set& error) {
  std::string summary = py::str(error.value());
  summary = std::string(py::str(error.type().attr("__name__"))) + (summary.empty() ? "" : ": " + summary);
  try {
    const py::object lines = py::module_::import("traceback")
                                 .attr("format_exception")(error.type(), error.value(), error.trace());
    std::string trace = py::str(py::str("").attr("join")(lines));
    while (!trace.empty() && trace.back() == '\n') trace.pop_back();
    return summary + "\n" + trace;
  } catch (py::error_already_set&) {
    return summary;  // the summary alone still says what went wrong
  }
}

namespace {

// The bound method to call each tick: `update` of an object, or the callable itself.
py::object update_of(const py::object& stage, const char* signature) {
  if (py::hasattr(stage, "update")) {
    py::object update = stage.attr("update");
    if (PyCallable_Check(update.ptr())) return update;
  } else if (PyCallable_Check(stage.ptr())) {
    return stage;
  }
  throw py::type_error(std::string(py::str(py::type::of(stage).attr("__name__"))) +
                       " is not a stage: it needs a method " + signature);
}

py::object reset_of(const py::object& stage) {
  if (py::hasattr(stage, "update") && py::hasattr(stage, "reset")) return stage.attr("reset");
  return py::none();
}

template <class Fn>
void call_python(Fn&& fn) {
  py::gil_scoped_acquire gil;
  try {
    fn();
  } catch (py::error_already_set& e) {
    // the engine turns this into "fault: controller python:X: <message>"
    throw std::runtime_error(describe(e));
  } catch (const py::cast_error& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace

const Curve& CurveView::get() const {
  std::shared_ptr<const Simulation> sim = strong ? strong : weak.lock();
  if (!sim) throw py::value_error("the curve's simulation no longer exists");
  const Curve* curve = sim->curve();
  if (curve == nullptr) throw py::value_error("no curve yet: call plan() or step() first");
  return *curve;
}

const DistanceField& FieldView::get() const {
  std::shared_ptr<const Simulation> sim = strong ? strong : weak.lock();
  if (!sim) throw py::value_error("the field's simulation no longer exists");
  if (sim->field() == nullptr) throw py::value_error("this simulation has no distance field");
  return *sim->field();
}

// ------------------------------------------------------------- controller

PyController::PyController(py::object stage)
    : stage_(std::move(stage)),
      update_(update_of(stage_, "update(state, reference) -> dq_cmd")),
      reset_(reset_of(stage_)) {}

PyController::~PyController() {
  // the Python references may be the last ones: drop them under the GIL
  py::gil_scoped_acquire gil;
  update_ = py::object();
  reset_ = py::object();
  stage_ = py::object();
}

void PyController::reset() {
  call_python([&] {
    if (!reset_.is_none()) reset_();
  });
}

ControlStatus PyController::update(const ControllerInput& input, ControllerOutput& output) {
  Eigen::VectorXd& dq_cmd = output.dq_cmd;
  call_python([&] {
    if (!limits_) limits_ = std::make_shared<const Limits>(make_limits(input.limits));
    StageState state{input.state, input.J, input.dt, limits_};
    const py::object out = update_(py::cast(std::move(state)), py::cast(input.reference));
    if (out.is_none()) throw std::runtime_error("update() returned None, expected one joint velocity [rad/s] per joint");
    try {
      dq_cmd = out.cast<Eigen::VectorXd>();
    } catch (const py::cast_error&) {
      throw std::runtime_error("update() returned " + std::string(py::str(py::repr(out))) +
                               ", expected a sequence of joint velocities [rad/s]");
    }
  });
  return ControlStatus::Ok;
}

// --------------------------------------------------------------- guidance

PyGuidance::PyGuidance(py::object stage)
    : stage_(std::move(stage)),
      update_(update_of(stage_, "update(curve, state, goal, field) -> Reference")),
      reset_(reset_of(stage_)) {}

PyGuidance::~PyGuidance() {
  py::gil_scoped_acquire gil;
  update_ = py::object();
  reset_ = py::object();
  stage_ = py::object();
}

void PyGuidance::reset() {
  call_python([&] {
    if (!reset_.is_none()) reset_();
  });
}

GuidanceStatus PyGuidance::update(const GuidanceInput& input, GuidanceOutput& output) {
  const Eigen::Quaterniond& goal_orientation = input.goal_orientation;
  const DistanceField* field = input.world.field;
  Reference& reference = output.reference;
  call_python([&] {
    StageState s{input.state, Jacobian(), 0.0, nullptr};
    const Eigen::Vector4d goal(goal_orientation.w(), goal_orientation.x(), goal_orientation.y(),
                               goal_orientation.z());
    // weak views: the simulation owns this guidance, a strong one would be a cycle
    py::object field_view = field != nullptr ? py::cast(FieldView{nullptr, sim_}) : py::none();
    const py::object out = update_(py::cast(CurveView{nullptr, sim_}), py::cast(std::move(s)), goal, field_view);
    reference = to_reference(out);
  });
  return GuidanceStatus::Ok;
}

Reference to_reference(const py::handle& value) {
  if (py::isinstance<Reference>(value)) return value.cast<Reference>();
  if (!py::isinstance<py::dict>(value))
    throw std::runtime_error("update() returned " + std::string(py::str(py::repr(value))) +
                             ", expected a vsnet.Reference or a dict with v_ref and w_ref");
  const py::dict d = py::reinterpret_borrow<py::dict>(value);
  Reference r;
  for (const char* required : {"v_ref", "w_ref"})
    if (!d.contains(required)) throw std::runtime_error(std::string("update() returned a dict without ") + required);
  r.v_ref = d["v_ref"].cast<Eigen::Vector3d>();
  r.w_ref = d["w_ref"].cast<Eigen::Vector3d>();
  if (d.contains("s_star")) r.s_star = d["s_star"].cast<double>();
  if (d.contains("progress")) r.progress = d["progress"].cast<double>();
  if (d.contains("cross_track")) r.cross_track = d["cross_track"].cast<Eigen::Vector3d>();
  // the optional joint reference (API 5): n entries each, checked by the engine
  if (d.contains("q_ref")) r.q_ref = d["q_ref"].cast<Eigen::VectorXd>();
  if (d.contains("dq_ref")) r.dq_ref = d["dq_ref"].cast<Eigen::VectorXd>();
  return r;
}

}  // namespace vsnet::python

#pragma once
// Python objects as pipeline stages: trampolines implementing the engine's
// Controller and Guidance interfaces by calling a Python object's update().
// The engine treats them like plugins, so every limit check, the reflex and
// the fault handling (an exception or a NaN ends the run with "fault: ...")
// apply to them unchanged.

#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "vsnet/sim/proximity.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/runner/result.h"

namespace vsnet {

class Simulation;

namespace python {

namespace py = pybind11;

/// Joint limits as arrays, one entry per joint (Python: `vsnet.Limits`).
struct Limits {
  Eigen::VectorXd lower, upper;  // [rad]
  Eigen::VectorXd velocity;      // [rad/s]
  Eigen::VectorXd acceleration;  // [rad/s^2]
  Eigen::VectorXd jerk;          // [rad/s^3]
  Eigen::VectorXd effort;        // [Nm]
};
Limits make_limits(const std::vector<JointLimits>& limits);

/// What a Python controller or guidance sees of the robot in one tick
/// (Python: `vsnet.RobotState`): a copy, so a script may keep it.
struct StageState {
  RobotState robot;
  Jacobian J;      // 6 x n tool Jacobian, world frame; empty for guidance
  double dt = 0.0; // [s] control period
  std::shared_ptr<const Limits> limits;
};

/// "python:" + the object's `name` attribute, else its class (or function) name.
PluginStamp stamp_of(const py::object& stage);

/// Formats the Python exception being handled, traceback included, for the
/// run's fault message: "ZeroDivisionError: division by zero\nTraceback ...".
std::string describe(py::error_already_set& error);

/// A live view of the current curve of a Simulation. Strong views (handed to
/// scripts) keep the simulation alive; weak ones (handed to a Python guidance
/// inside the loop, which the simulation owns) do not, to avoid a cycle.
struct CurveView {
  std::shared_ptr<const Simulation> strong;
  std::weak_ptr<const Simulation> weak;
  /// The curve, or a Python exception when there is none or the sim is gone.
  const Curve& get() const;
};

/// A view of a Simulation's distance field, with the same ownership rules.
struct FieldView {
  std::shared_ptr<const Simulation> strong;
  std::weak_ptr<const Simulation> weak;
  const DistanceField& get() const;
};

class PyController final : public Controller {
 public:
  /// `stage`: an object with update(state, reference) (and optionally
  /// reset()), or a callable taking (state, reference).
  explicit PyController(py::object stage);
  ~PyController() override;
  void reset() override;
  ControlStatus update(const ControllerInput& input, ControllerOutput& output) override;
  /// A Python controller may use the pairs: it gets all the engine offers.
  double proximity_cutoff() const override { return ProximityQuery::kDefaultCutoff; }

 private:
  py::object stage_, update_, reset_;
  std::shared_ptr<const Limits> limits_;  // built at the first update, shared by every state
};

class PyGuidance final : public Guidance {
 public:
  /// `stage`: an object with update(curve, state, goal, field) -> Reference
  /// (or a dict with v_ref, w_ref and optionally s_star, progress,
  /// cross_track, q_ref, dq_ref), and optionally reset(); or such a callable.
  explicit PyGuidance(py::object stage);
  /// The simulation calling it, for the curve and field views it hands out.
  void attach(std::weak_ptr<const Simulation> sim) { sim_ = std::move(sim); }
  ~PyGuidance() override;
  void reset() override;
  GuidanceStatus update(const GuidanceInput& input, GuidanceOutput& output) override;

 private:
  py::object stage_, update_, reset_;
  std::weak_ptr<const Simulation> sim_;
};

/// A Reference from a guidance's return value; throws std::runtime_error.
Reference to_reference(const py::handle& value);

}  // namespace python
}  // namespace vsnet

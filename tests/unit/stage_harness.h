#pragma once
// Runs plugin stages the way the engine does, for the plugin tests: the
// input structs built from loose test data, completed as the engine would
// complete them (before the first command the previous ones are zeros), and
// checked against their contract (check_input) before the call, so a test
// can only ever give a stage an input the engine could give it (a breach
// throws, which fails the test). No gtest here: benchmarks use it too.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/plugin/plugin_registry.h"

namespace vsnet::test {

/// A straight curve from a to b [m] parametrised by arc length (by default
/// 1 m along +x from the origin): guidance tested without any trajectory plugin.
class LineCurve : public Curve {
 public:
  explicit LineCurve(Eigen::Vector3d a = Eigen::Vector3d::Zero(), Eigen::Vector3d b = Eigen::Vector3d::UnitX())
      : a_(a), b_(b) {}
  double length() const override { return (b_ - a_).norm(); }
  Eigen::Vector3d position(double s) const override { return a_ + std::clamp(s, 0.0, length()) * tangent(s); }
  Eigen::Vector3d tangent(double) const override { return (b_ - a_).normalized(); }
  Eigen::Vector3d second_derivative(double) const override { return Eigen::Vector3d::Zero(); }
  double closest(const Eigen::Vector3d& p, double) const override {
    return std::clamp((p - a_).dot(tangent(0)), 0.0, length());
  }

 private:
  Eigen::Vector3d a_, b_;
};

inline void require_contract(const std::string& breach) {
  if (!breach.empty()) throw std::logic_error("a test gave a stage an input the engine never gives: " + breach);
}

/// A one-joint robot for the stage inputs that need a RobotView (planners,
/// trajectories): today's planners read only the tool pose and the task.
inline const RobotView& dummy_robot() {
  static const RobotModel model = RobotModel::parse_urdf(
      "<robot name='dummy'><link name='base'/><link name='tip'/>"
      "<joint name='j1' type='revolute'><parent link='base'/><child link='tip'/>"
      "<axis xyz='0 0 1'/><limit lower='-3' upper='3' velocity='2' effort='10'/></joint></robot>",
      "stage_harness");
  static const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  static const Frame tool{1, Eigen::Isometry3d::Identity()};
  static const RobotView view{model, base, tool};
  return view;
}

inline const EmptyWorldQuery& empty_query() {
  static const EmptyWorldQuery query;
  return query;
}

/// A static world without obstacles, with `field` (may be null).
inline WorldView world_with(const DistanceField* field) {
  static const std::vector<ObstaclePose> none;
  WorldView world{empty_query(), none};
  world.field = field;
  return world;
}

/// What a planner test gives: the loose parts of a PlannerInput.
struct PlannerCase {
  Eigen::Isometry3d start_tool = Eigen::Isometry3d::Identity();
  TaskSpec task;
  Eigen::AlignedBox3d bounds;
  const DistanceField* field = nullptr;
};

inline PlanStatus plan(Planner& planner, const PlannerCase& c, Path& out) {
  const Eigen::VectorXd start_q = Eigen::VectorXd::Zero(dummy_robot().model.dof());
  const WorldView world = world_with(c.field);
  const PlannerInput in{c.start_tool, start_q, dummy_robot(), c.task, c.bounds, world};
  require_contract(check_input(in));
  out = Path();
  return planner.plan(in, out);
}

/// Builds the trajectory; the curve (valid until the next build) or null.
inline const Curve* build(Trajectory& trajectory, const Path& path, PlanStatus* status = nullptr,
                          std::string* reason = nullptr) {
  const WorldView world = world_with(nullptr);
  const TrajectoryInput in{path, dummy_robot(), world};
  TrajectoryOutput out;
  const PlanStatus s = check_input(in).empty() ? trajectory.build(in, out) : PlanStatus::InvalidInput;
  if (status != nullptr) *status = s;
  if (reason != nullptr) *reason = out.reason;
  return s == PlanStatus::Ok ? out.curve : nullptr;
}

/// A trajectory instance with the curve of its last successful build, so
/// that a test reads `t->curve()` and rebuilds with `t->build(path)`.
struct BuiltTrajectory {
  PluginInstance<Trajectory> trajectory;
  const Curve* last = nullptr;
  const Curve& curve() const { return *last; }
  PlanStatus build(const Path& path) {
    PlanStatus status = PlanStatus::Ok;
    if (const Curve* c = test::build(*trajectory, path, &status)) last = c;
    return status;
  }
  BuiltTrajectory* operator->() { return this; }
};

/// The engine's state before the first command: empty histories are zeros.
inline RobotState completed(RobotState state) {
  const Eigen::Index n = state.q.size();
  for (Eigen::VectorXd* v : {&state.dq, &state.dq_cmd_prev, &state.dq_cmd_prevprev})
    if (v->size() != n) *v = Eigen::VectorXd::Zero(n);
  return state;
}

/// One guidance tick on the dummy robot: a state given as a tool pose only
/// (the guidance tests') gets the dummy's joint vectors, at zero.
inline Reference guide(Guidance& guidance, const Curve& curve, const RobotState& state,
                       const Eigen::Quaterniond& goal, const DistanceField* field,
                       GuidanceStatus* status = nullptr) {
  RobotState joints = state;
  if (joints.q.size() == 0) joints.q = Eigen::VectorXd::Zero(dummy_robot().model.dof());
  const RobotState s = completed(joints);
  const WorldView world = world_with(field);
  const GuidanceInput in{curve, nullptr, s, goal, dummy_robot(), world};
  require_contract(check_input(in));
  GuidanceOutput out;
  const GuidanceStatus st = guidance.update(in, out);
  if (status != nullptr) *status = st;
  return out.reference;
}

/// One controller tick; dq gets the command, `reason` the status's reason.
inline ControlStatus control(Controller& controller, const RobotState& state, const Reference& reference,
                             const Jacobian& J, const std::vector<JointLimits>& limits, double dt,
                             Eigen::VectorXd& dq, const std::vector<ProximityPair>* pairs = nullptr,
                             std::string* reason = nullptr) {
  const RobotState s = completed(state);
  const ControllerInput in{s, reference, J, limits, dt, pairs ? *pairs : kNoProximityPairs};
  require_contract(check_input(in));
  ControllerOutput out;
  out.dq_cmd = Eigen::VectorXd::Zero(J.cols());
  const ControlStatus status = controller.update(in, out);
  dq = out.dq_cmd;
  if (reason != nullptr) *reason = out.reason;
  return status;
}

}  // namespace vsnet::test

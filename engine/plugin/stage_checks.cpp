// The engine's side of the stage contract: what every input struct
// guarantees, checked once before each call so that no plugin re-checks it.
#include <cmath>
#include <string>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet {
namespace {

std::string size_text(const char* what, Eigen::Index size, Eigen::Index n) {
  return std::string(what) + " has " + std::to_string(size) + " entries, expected " + std::to_string(n);
}

// "" when v has n finite entries.
std::string check_vector(const char* what, const Eigen::VectorXd& v, Eigen::Index n) {
  if (v.size() != n) return size_text(what, v.size(), n);
  if (!v.allFinite()) return std::string(what) + " is not finite";
  return "";
}

// "" when v is empty or has n finite entries (the optional joint data).
std::string check_optional(const char* what, const Eigen::VectorXd& v, Eigen::Index n) {
  return v.size() == 0 ? "" : check_vector(what, v, n);
}

std::string check_state(const RobotState& s, Eigen::Index n) {
  for (const auto& [what, v] : {std::pair<const char*, const Eigen::VectorXd*>{"state.q", &s.q},
                                {"state.dq", &s.dq},
                                {"state.dq_cmd_prev", &s.dq_cmd_prev},
                                {"state.dq_cmd_prevprev", &s.dq_cmd_prevprev}}) {
    if (std::string e = check_vector(what, *v, n); !e.empty()) return e;
  }
  if (!std::isfinite(s.t) || !s.tool.matrix().allFinite() || !s.tool_linear_velocity.allFinite() ||
      !s.tool_angular_velocity.allFinite()) {
    return "state's time or tool pose / velocity is not finite";
  }
  return "";
}

}  // namespace

std::string check_input(const PlannerInput& in) {
  const Eigen::Index n = in.robot.model.dof();
  // not "within the limits": a run that goes on after a limit violation
  // (abort_on_limit_violation: false) may start its next task just past one
  if (std::string e = check_vector("start_q", in.start_q, n); !e.empty()) return e;
  if (!in.start_tool.matrix().allFinite() || !in.task.goal.matrix().allFinite()) return "a pose is not finite";
  for (const Eigen::Vector3d& v : in.task.via)
    if (!v.allFinite()) return "a via point is not finite";
  if (!in.task.approach_direction.allFinite() || !std::isfinite(in.task.approach_distance))
    return "the approach is not finite";
  return "";
}

std::string check_input(const TrajectoryInput& in) {
  const Path& path = in.path;
  const Eigen::Index n = in.robot.model.dof();
  for (const Eigen::Vector3d& w : path.waypoints)
    if (!w.allFinite()) return "a waypoint is not finite";
  for (const Eigen::VectorXd& q : path.joint_waypoints)
    if (std::string e = check_vector("a joint waypoint", q, n); !e.empty()) return e;
  if (path.waypoints.size() < 2 && path.joint_waypoints.size() < 2) return "fewer than 2 waypoints";
  return "";
}

std::string check_input(const GuidanceInput& in) {
  return check_state(in.state, in.robot.model.dof());
}

std::string check_input(const ControllerInput& in) {
  const Eigen::Index n = in.J.cols();
  if (n == 0) return "J has no columns";
  if (std::string e = check_state(in.state, n); !e.empty()) return e;
  if (static_cast<Eigen::Index>(in.limits.size()) != n) return size_text("limits", in.limits.size(), n);
  if (!(in.dt > 0.0) || !std::isfinite(in.dt)) return "dt is not a positive finite period";
  if (!in.J.allFinite()) return "J is not finite";
  const Reference& r = in.reference;
  if (!r.v_ref.allFinite() || !r.w_ref.allFinite() || !std::isfinite(r.s_star) ||
      !std::isfinite(r.progress) || !r.cross_track.allFinite()) {
    return "the reference is not finite";
  }
  if (std::string e = check_optional("reference.q_ref", r.q_ref, n); !e.empty()) return e;
  return check_optional("reference.dq_ref", r.dq_ref, n);
}

}  // namespace vsnet

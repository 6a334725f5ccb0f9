#include "vsnet/runner/diagnosis.h"

#include <cmath>
#include <cstdio>

namespace vsnet {
namespace {

// The joint nearest a position limit, and which limit.
WhyRecord::JointLimit nearest_limit(const Eigen::VectorXd& q, const std::vector<JointLimits>& limits) {
  WhyRecord::JointLimit nearest;
  for (std::size_t i = 0; i < limits.size() && static_cast<Eigen::Index>(i) < q.size(); ++i) {
    const double to_lower = q[static_cast<Eigen::Index>(i)] - limits[i].lower;
    const double to_upper = limits[i].upper - q[static_cast<Eigen::Index>(i)];
    const double margin = std::min(to_lower, to_upper);
    if (nearest.joint != 0 && !(margin < nearest.margin_rad)) continue;
    nearest.joint = static_cast<int>(i) + 1;
    nearest.side = to_lower <= to_upper ? "lower" : "upper";
    nearest.margin_rad = margin;
  }
  nearest.at_limit = nearest.joint != 0 && nearest.margin_rad < kAtLimitRad;
  return nearest;
}

WhyRecord::Damper nearest_damper(const RunEndState& end) {
  WhyRecord::Damper damper;
  if (end.pairs == nullptr || end.pairs->empty() || end.model == nullptr || end.obstacles == nullptr) return damper;
  const ProximityPair& pair = end.pairs->front();  // nearest first (ControllerInput::proximity)
  const auto& links = end.model->links();
  if (pair.link < 0 || pair.link >= static_cast<int>(links.size())) return damper;
  damper.present = true;
  damper.link = links[static_cast<std::size_t>(pair.link)].name;
  // the ground's pair comes after the obstacles (ProximityQuery::ground_index)
  const int count = static_cast<int>(end.obstacles->size());
  damper.obstacle = pair.obstacle >= 0 && pair.obstacle < count ? (*end.obstacles)[static_cast<std::size_t>(pair.obstacle)].name
                    : pair.obstacle == count                    ? "ground"
                                                                : "obstacle " + std::to_string(pair.obstacle);
  damper.distance_m = pair.distance;
  damper.cutoff_m = end.proximity_cutoff_m;
  return damper;
}

std::string text(const char* format, double a, double b = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

// "position error 91.5 mm > 1 mm" or "orientation within 0.02 rad"
std::string error_part(const WhyRecord& w) {
  if (!std::isfinite(w.position_error_m)) return "";
  std::string s;
  if (!w.position_within) s += text("position error %.1f mm > %.3g mm", 1e3 * w.position_error_m, 1e3 * w.position_tolerance_m);
  if (!w.orientation_within)
    s += (s.empty() ? "" : ", ") +
         text("orientation error %.3f rad > %.3g rad", w.orientation_error_rad, w.orientation_tolerance_rad);
  if (s.empty()) return "";  // both within: nothing held the tool short
  if (w.position_within) s += text(" (position within, %.2f mm)", 1e3 * w.position_error_m);
  if (w.orientation_within) s += text(" (orientation within, %.3f rad)", w.orientation_error_rad);
  return s;
}

}  // namespace

WhyRecord diagnose(const RunEndState& end) {
  WhyRecord w;
  w.present = true;
  w.task = end.task;
  w.position_error_m = end.position_error_m;
  w.orientation_error_rad = end.orientation_error_rad;
  w.position_tolerance_m = end.position_tolerance_m;
  w.orientation_tolerance_rad = end.orientation_tolerance_rad;
  w.position_within = end.position_error_m <= end.position_tolerance_m;
  w.orientation_within = end.orientation_error_rad <= end.orientation_tolerance_rad;
  if (std::isfinite(end.position_error_m)) {  // the robot stepped at least once
    w.tool_speed_m_s = end.tool_linear_velocity.norm();
    w.tool_angular_speed_rad_s = end.tool_angular_velocity.norm();
    w.stalled = w.tool_speed_m_s < kStalledLinear && w.tool_angular_speed_rad_s < kStalledAngular;
  }
  w.damper = nearest_damper(end);
  if (end.q != nullptr && end.limits != nullptr) w.joint_limit = nearest_limit(*end.q, *end.limits);
  if (end.first_violation != nullptr) {
    const LimitViolation& v = *end.first_violation;
    w.limit_violation = {true, v.t, v.joint + 1, to_string(v.kind), v.value, v.limit};
  }
  if (end.first_contact != nullptr) w.contact = {true, *end.first_contact};
  w.controller_status = to_string(end.controller_status);
  w.controller_reason = end.controller_reason;
  w.summary = why_clause(w);
  return w;
}

std::string why_clause(const WhyRecord& w) {
  std::vector<std::string> parts;
  if (std::string errors = error_part(w); !errors.empty()) parts.push_back(errors);
  if (std::isfinite(w.tool_speed_m_s))
    parts.push_back(w.stalled ? "stalled" : text("moving at %.1f mm/s", 1e3 * w.tool_speed_m_s));
  if (w.damper.present)
    parts.push_back("nearest damper pair " + w.damper.link + " / " + w.damper.obstacle +
                    text(" at %.1f mm", 1e3 * w.damper.distance_m));
  if (w.joint_limit.at_limit) {
    const double margin = w.joint_limit.margin_rad;
    parts.push_back("joint " + std::to_string(w.joint_limit.joint) +
                    (margin < 0.0 ? text(" %.4f rad past its ", -margin) : text(" %.4f rad from its ", margin)) +
                    w.joint_limit.side + " limit");
  }
  if (w.controller_status != "ok" && !w.controller_status.empty())
    parts.push_back("controller " + w.controller_status +
                    (w.controller_reason.empty() ? "" : ": " + w.controller_reason));
  std::string clause;
  for (const std::string& p : parts) clause += (clause.empty() ? "" : "; ") + p;
  return clause;
}

}  // namespace vsnet

#include "los.h"

#include "vsnet/geometry/rotation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "vsnet/world/distance_field.h"

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Defaults: v_max, v_min and kappa(s) = sqrt(s*/L) are the thesis's chapter 5
// values; it gives none for c1, the lookahead or d_safe (see README).
constexpr ParamSpec kParams[] = {
    {.name = "lookahead", .type = ParamType::Number, .default_value = "0", .unit = "m",
     .min = 0.0, .max = kInf, .doc = "the tangent of eq. 4.11 is taken this far ahead of s*"},
    {.name = "c1", .type = ParamType::Number, .default_value = "20", .unit = "1/m", .min = 0.0,
     .max = kInf, .doc = "weight of the cross-track vector against the unit tangent (eq. 4.11)"},
    {.name = "v_max", .type = ParamType::Number, .default_value = "0.15", .unit = "m/s", .min = 0.0,
     .max = kInf, .doc = "tool speed farther than d_safe from every obstacle"},
    {.name = "v_min", .type = ParamType::Number, .default_value = "0.04", .unit = "m/s", .min = 0.0,
     .max = kInf, .doc = "tool speed at an obstacle (<= v_max)"},
    {.name = "d_safe", .type = ParamType::Number, .default_value = "0.1", .unit = "m", .min = 1e-6,
     .max = kInf, .doc = "closer than this to an obstacle the speed falls towards v_min"},
    {.name = "speed_profile", .type = ParamType::String, .default_value = "linear", .unit = "",
     .choices = "linear|exponential", .doc = "how the speed falls inside d_safe (4.3.1.3)"},
    {.name = "exponential_rate", .type = ParamType::Number, .default_value = "3", .unit = "",
     .min = 1e-3, .max = 100.0, .doc = "shape k of the exponential profile: larger keeps speed longer"},
    params::kApproachRadius,
    {.name = "max_lateral_accel", .type = ParamType::Number, .default_value = "0", .unit = "m/s^2",
     .min = 0.0, .max = kInf, .doc = "speed <= sqrt(a / curvature) ahead; 0 turns the bound off"},
    {.name = "curvature_preview", .type = ParamType::Number, .default_value = "0.05", .unit = "m",
     .min = 0.0, .max = kInf, .doc = "the curvature bound looks this far ahead of s*"},
    {.name = "orientation_error", .type = ParamType::String, .default_value = "quaternion",
     .unit = "", .choices = "quaternion|euler",
     .doc = "rotation vector of R_goal R^T, or the thesis's roll-pitch-yaw difference (wraps at pi)"},
    {.name = "orientation_gain", .type = ParamType::String, .default_value = "sqrt_progress",
     .unit = "", .choices = "sqrt_progress|constant",
     .doc = "kappa(s) = k_w sqrt(s*/L) (eq. 4.13) or k_w"},
    {.name = "k_w", .type = ParamType::Number, .default_value = "1", .unit = "1/s", .min = 0.0,
     .max = kInf, .doc = "orientation gain: w_ref = kappa(s) * orientation error"},
    params::kWMax,
    {.name = "s_star", .type = ParamType::String, .default_value = "search", .unit = "",
     .choices = "search|brute_force",
     .doc = "closest point: the curve's warm-started search, or dense sampling (validation)"},
    {.name = "brute_force_step", .type = ParamType::Number, .default_value = "0.0005", .unit = "m",
     .min = 1e-6, .max = kInf, .doc = "sample spacing of the brute-force closest point"},
};

Eigen::Vector3d normalized_or(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : fallback;
}

}  // namespace

Los::Los(const Params& params)
    : lookahead_(params.number("lookahead")),
      c1_(params.number("c1")),
      v_max_(params.number("v_max")),
      v_min_(params.number("v_min")),
      d_safe_(params.number("d_safe")),
      profile_(params.string("speed_profile") == "exponential" ? SpeedProfile::Exponential
                                                               : SpeedProfile::Linear),
      exponential_rate_(params.number("exponential_rate")),
      approach_radius_(params.number("approach_radius")),
      max_lateral_accel_(params.number("max_lateral_accel")),
      curvature_preview_(params.number("curvature_preview")),
      orientation_error_(params.string("orientation_error") == "euler" ? OrientationError::Euler
                                                                       : OrientationError::Quaternion),
      orientation_gain_(params.string("orientation_gain") == "constant" ? OrientationGain::Constant
                                                                        : OrientationGain::SqrtProgress),
      k_w_(params.number("k_w")),
      w_max_(params.number("w_max")),
      s_star_method_(params.string("s_star") == "brute_force" ? SStarMethod::BruteForce
                                                              : SStarMethod::Search),
      brute_force_step_(params.number("brute_force_step")) {
  if (v_min_ > v_max_)
    throw ParamError("v_min", "must not exceed v_max (" + params.text("v_max") + "), got " +
                                  params.text("v_min"));
}

double Los::obstacle_speed(double d) const {
  if (!(d < d_safe_)) return v_max_;  // also a missing field (d = inf)
  const double x = std::max(0.0, d) / d_safe_;
  if (profile_ == SpeedProfile::Linear) return v_min_ + (v_max_ - v_min_) * x;
  // (1 - e^{-k x}) / (1 - e^{-k}): v_min at the obstacle, v_max at d_safe, and
  // steepest near the obstacle, where slowing down matters
  const double k = exponential_rate_;
  return v_min_ + (v_max_ - v_min_) * (-std::expm1(-k * x)) / (-std::expm1(-k));
}

Eigen::Vector3d Los::orientation_error(const Eigen::Quaterniond& tool,
                                       const Eigen::Quaterniond& goal) const {
  if (orientation_error_ == OrientationError::Euler) {
    // the thesis's eq. 4.12 with the sign that shrinks the error: Theta_goal - Theta,
    // each angle in its principal range, so the difference jumps by 2 pi where
    // the measured roll (or yaw) wraps (its Figure 5.13, section 6.3)
    return roll_pitch_yaw(goal.normalized().toRotationMatrix()) -
           roll_pitch_yaw(tool.normalized().toRotationMatrix());
  }
  return rotation_vector_error(goal, tool);
}

double Los::brute_force_closest(const Curve& curve, const Eigen::Vector3d& p) const {
  const double length = curve.length();
  const int count = std::max(1, static_cast<int>(std::ceil(length / brute_force_step_)));
  double best_s = 0.0, best_d = kInf;
  for (int k = 0; k <= count; ++k) {
    const double s = length * k / count;
    const double d = (curve.position(s) - p).squaredNorm();
    if (d < best_d) {  // strict: ties keep the earlier arc length
      best_d = d;
      best_s = s;
    }
  }
  return best_s;
}

GuidanceStatus Los::update(const GuidanceInput& in, GuidanceOutput& out) {
  const Curve& curve = in.curve;
  const RobotState& state = in.state;
  const DistanceField* field = in.world.field;  // declared in kInfo: the engine always builds one
  Reference& ref = out.reference;
  const Eigen::Vector3d p = state.tool.translation();
  const double length = curve.length();

  // s*: warm-started from the last tick; the first tick after reset starts
  // where the path starts, at the tool
  if (s_star_method_ == SStarMethod::BruteForce) {
    s_star_ = brute_force_closest(curve, p);
  } else {
    s_star_ = curve.closest(p, has_s_star_ ? s_star_ : 0.0);
  }
  has_s_star_ = true;
  const double s = s_star_;
  ref.s_star = s;
  ref.progress = length > 0.0 ? std::clamp(s / length, 0.0, 1.0) : 1.0;
  ref.cross_track = curve.position(s) - p;  // v_e(s*)

  // direction (eq. 4.11): the cross-track vector pulls onto the curve, the
  // unit tangent a lookahead ahead moves along it
  const Eigen::Vector3d end = curve.position(length);
  const Eigen::Vector3d to_end = end - p;
  Eigen::Vector3d along = normalized_or(curve.tangent(std::min(length, s + lookahead_)),
                                        normalized_or(to_end, Eigen::Vector3d::Zero()));
  // Near the end the tangent term turns towards the end point: the tangent
  // at the end points past the goal, and c1 v_e + t would balance 1/c1
  // beyond it instead of stopping there. The blend spans the lookahead, at
  // least a fifth of the approach radius (1 cm by default).
  const double to_go_along = length - s;
  const double blend_span = std::max(lookahead_, 0.2 * approach_radius_);
  const double blend = std::clamp(1.0 - to_go_along / blend_span, 0.0, 1.0);
  if (blend > 0.0 && to_end.norm() > 1e-12) {
    along = normalized_or((1.0 - blend) * along + blend * to_end.normalized(), to_end.normalized());
  }
  const Eigen::Vector3d direction = normalized_or(c1_ * ref.cross_track + along, Eigen::Vector3d::Zero());

  // magnitude: the distance field at the tool (4.3.1.3); without a field, v_max
  double speed = obstacle_speed(field != nullptr && !field->empty() ? field->distance(p) : kInf);
  if (max_lateral_accel_ > 0.0) {
    // curvature-aware (chapter 7): |v|^2 kappa <= a over the stretch just ahead
    double kappa = 0.0;
    constexpr int kSamples = 5;
    for (int i = 0; i < kSamples; ++i) {
      const double si = std::min(length, s + curvature_preview_ * i / (kSamples - 1));
      kappa = std::max(kappa, curve.second_derivative(si).norm());
    }
    if (kappa > 0.0) speed = std::min(speed, std::sqrt(max_lateral_accel_ / kappa));
  }
  // the final approach: |v| = k * distance to go, an exponential convergence
  // that reaches any tolerance and cannot overshoot; the larger of the two
  // distances keeps a path that ends near where it passed from braking early
  const double to_go = std::max(to_end.norm(), to_go_along);
  speed = std::min(speed, v_max_ / approach_radius_ * to_go);
  ref.v_ref = speed * direction;

  // rotation (eq. 4.12-4.13): kappa(s) times the orientation error
  const double gain =
      k_w_ * (orientation_gain_ == OrientationGain::SqrtProgress ? std::sqrt(ref.progress) : 1.0);
  Eigen::Vector3d w = gain * orientation_error(Eigen::Quaterniond(state.tool.rotation()), in.goal_orientation);
  const double w_norm = w.norm();
  if (w_norm > w_max_) w *= w_max_ / w_norm;
  ref.w_ref = w;
  return GuidanceStatus::Ok;
}

VSNET_DEFINE_PLUGIN(Los, "los", "1.0.0",
    "line-of-sight guidance onto the curve (thesis 4.3): field-scaled speed, kappa(s) orientation",
    kParams, /*needs_distance_field=*/true)

}  // namespace vsnet::plugins

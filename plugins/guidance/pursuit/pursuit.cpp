#include "pursuit.h"

#include "vsnet/geometry/rotation.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "lookahead", .type = ParamType::Number, .default_value = "0.05", .unit = "m",
     .min = 0.0, .max = kInf, .doc = "aim at the curve point this far ahead of the closest point"},
    {.name = "v_max", .type = ParamType::Number, .default_value = "0.15", .unit = "m/s",
     .min = 0.0, .max = kInf, .doc = "cruise speed of the tool"},
    params::kApproachRadius,
    {.name = "k_w", .type = ParamType::Number, .default_value = "1.0", .unit = "1/s",
     .min = 0.0, .max = kInf, .doc = "orientation gain: w_ref = k_w * rotation error"},
    params::kWMax,
};

}  // namespace

Pursuit::Pursuit(const Params& params)
    : lookahead_(params.number("lookahead")),
      v_max_(params.number("v_max")),
      approach_radius_(params.number("approach_radius")),
      k_w_(params.number("k_w")),
      w_max_(params.number("w_max")) {}

GuidanceStatus Pursuit::update(const GuidanceInput& in, GuidanceOutput& out) {
  const Curve& curve = in.curve;
  const RobotState& state = in.state;
  Reference& ref = out.reference;
  const Eigen::Vector3d p = state.tool.translation();
  const double length = curve.length();

  // the first tick after reset starts where the path starts: the tool
  s_star_ = curve.closest(p, has_s_star_ ? s_star_ : 0.0);
  has_s_star_ = true;
  ref.s_star = s_star_;
  ref.progress = length > 0.0 ? std::clamp(s_star_ / length, 0.0, 1.0) : 1.0;
  ref.cross_track = curve.position(s_star_) - p;

  // Distance still to go: along the path, or straight to the end when that
  // is longer (off the path near the end). Taking the larger one keeps a path
  // that ends near where it passed earlier from braking early.
  const Eigen::Vector3d end = curve.position(length);
  const double to_go = std::max((end - p).norm(), length - s_star_);
  // |v| = k * distance inside the radius: exponential convergence onto the
  // end point, which reaches any tolerance, unlike a constant-speed stop
  const double speed = std::min(v_max_, v_max_ / approach_radius_ * to_go);

  const Eigen::Vector3d aim = curve.position(std::min(length, s_star_ + lookahead_)) - p;
  const double aim_norm = aim.norm();
  if (aim_norm > 1e-12) ref.v_ref = speed * aim / aim_norm;

  // rotation error in the world frame: R_goal R_tool^T as a rotation vector
  Eigen::Vector3d w = k_w_ * rotation_vector_error(in.goal_orientation, Eigen::Quaterniond(state.tool.rotation()));
  const double w_norm = w.norm();
  if (w_norm > w_max_) w *= w_max_ / w_norm;
  ref.w_ref = w;
  return GuidanceStatus::Ok;
}

VSNET_DEFINE_PLUGIN(Pursuit, "pursuit", "1.0.0",
    "pure pursuit of the point a lookahead ahead on the curve; speed-capped, linear stop at the end", kParams)

}  // namespace vsnet::plugins

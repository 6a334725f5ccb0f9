#include "waypoint_los.h"

#include "vsnet/geometry/rotation.h"
#include "vsnet/world/distance_field.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

// Eq. A.9's yaw as printed, arctan(y / x): in [-pi/2, pi/2], continuous
// across the robot's back (x < 0, y = 0), where atan2 wraps, and jumping by
// pi at its sides (x = 0) instead.
double arctan_bearing(const Eigen::Vector3d& p) {
  if (p.x() == 0.0) return p.y() == 0.0 ? 0.0 : std::copysign(M_PI / 2, p.y());
  return std::atan(p.y() / p.x());
}

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "waypoint_spacing", .type = ParamType::Number, .default_value = "0.02", .unit = "m",
     .min = 1e-3, .max = kInf,
     .doc = "the curve is read as discrete waypoints this far apart (the chapter 5 voxel)"},
    {.name = "acceptance_radius", .type = ParamType::Number, .default_value = "0.02", .unit = "m",
     .min = 1e-4, .max = kInf, .doc = "circle of acceptance of each waypoint (A.1.1: one voxel)"},
    {.name = "v_max", .type = ParamType::Number, .default_value = "0.3", .unit = "m/s", .min = 0.0,
     .max = kInf, .doc = "tool speed beyond d_safe of every obstacle (the 5.4 experiments: 0.3)"},
    {.name = "v_min", .type = ParamType::Number, .default_value = "0.04", .unit = "m/s", .min = 0.0,
     .max = kInf, .doc = "tool speed at an obstacle, <= v_max (4.3.1.3, linear in between)"},
    {.name = "d_safe", .type = ParamType::Number, .default_value = "0.1", .unit = "m", .min = 1e-4,
     .max = kInf, .doc = "closer than this to an obstacle the speed falls towards v_min"},
    params::kApproachRadius,
    {.name = "fine_distance", .type = ParamType::Number, .default_value = "0.1", .unit = "m",
     .min = 0.0, .max = kInf,
     .doc = "the last this much of the path is the fine path: rotate towards the goal (A.2.2)"},
    {.name = "orientation_gain", .type = ParamType::String, .default_value = "constant",
     .unit = "", .choices = "constant|sqrt_progress",
     .doc = "gain on the fine path: k_w (A.2.2's constant) or k_w sqrt(s*/L) (eq. 4.13)"},
    {.name = "k_w", .type = ParamType::Number, .default_value = "1", .unit = "1/s", .min = 0.0,
     .max = kInf, .doc = "orientation gain: w_ref = k_w (Theta_d - Theta)"},
    params::kWMax,
    {.name = "yaw_target", .type = ParamType::String, .default_value = "atan2", .unit = "",
     .choices = "atan2|arctan",
     .doc = "rough-path yaw: atan2(y, x) (faces away everywhere, wraps behind the base) or eq. A.9 "
            "as printed, arctan(y / x) (in (-pi/2, pi/2): faces the base behind it, no wrap there)"},
    {.name = "euler_difference", .type = ParamType::String, .default_value = "wrapped", .unit = "",
     .choices = "wrapped|raw",
     .doc = "each angle difference brought into (-pi, pi], or raw: the thesis's, jumps by 2 pi at a wrap"},
};

}  // namespace

WaypointLos::WaypointLos(const Params& params)
    : waypoint_spacing_(params.number("waypoint_spacing")),
      acceptance_radius_(params.number("acceptance_radius")),
      v_max_(params.number("v_max")),
      v_min_(params.number("v_min")),
      d_safe_(params.number("d_safe")),
      approach_radius_(params.number("approach_radius")),
      fine_distance_(params.number("fine_distance")),
      k_w_(params.number("k_w")),
      gain_sqrt_progress_(params.string("orientation_gain") == "sqrt_progress"),
      w_max_(params.number("w_max")),
      wrap_difference_(params.string("euler_difference") == "wrapped"),
      yaw_arctan_(params.string("yaw_target") == "arctan") {
  if (v_min_ > v_max_)
    throw ParamError("v_min", "must not exceed v_max (" + params.text("v_max") + "), got " +
                                  params.text("v_min"));
}

void WaypointLos::sample_waypoints(const Curve& curve) {
  const double length = curve.length();
  const int count = std::max(1, static_cast<int>(std::ceil(length / waypoint_spacing_)));
  waypoints_.clear();
  waypoint_s_.clear();
  for (int k = 0; k <= count; ++k) {
    const double s = length * k / count;
    waypoints_.push_back(curve.position(s));
    waypoint_s_.push_back(s);
  }
  curve_length_ = length;
  curve_ = &curve;
}

// A.1.1: n is the waypoint closest to the tool; the reference is waypoint
// n + 1, v_e points from the tool to it, v_{n+1} from it to n + 2, and
// v = c1 v_e + c2 v_{n+1} with c1 + c2 = 1: c1 = 1 outside the circle of
// acceptance of n, inside it c2 grows linearly to 1 at n's centre (our
// reading of the missing Figure A.2). Returns the unit direction.
Eigen::Vector3d WaypointLos::translation(const Eigen::Vector3d& p, Reference& ref) const {
  const int last = static_cast<int>(waypoints_.size()) - 1;
  int n = 0;
  double best = kInf;
  for (int i = 0; i <= last; ++i) {
    const double d = (waypoints_[i] - p).squaredNorm();
    if (d < best) {  // strict: ties keep the earlier waypoint
      best = d;
      n = i;
    }
  }
  const int target = std::min(n + 1, last);
  ref.s_star = waypoint_s_[n];
  ref.cross_track = waypoints_[n] - p;
  const Eigen::Vector3d v_e = waypoints_[target] - p;
  const Eigen::Vector3d v_next =
      target < last ? Eigen::Vector3d(waypoints_[target + 1] - waypoints_[target]) : Eigen::Vector3d::Zero();
  const double d_n = std::sqrt(best);
  const double c2 = d_n < acceptance_radius_ ? 1.0 - d_n / acceptance_radius_ : 0.0;
  const auto unit = [](const Eigen::Vector3d& v) {
    const double norm = v.norm();
    return norm > 1e-12 ? Eigen::Vector3d(v / norm) : Eigen::Vector3d::Zero();
  };
  // both vectors as directions: v_e shrinks to zero at the waypoint, v_next
  // is one spacing long; unnormalised, c1 v_e would vanish where it matters
  Eigen::Vector3d v = (1.0 - c2) * unit(v_e) + c2 * unit(v_next);
  if (v.norm() < 1e-9) v = v_e;  // at the last waypoint: head straight for it
  return unit(v);
}

GuidanceStatus WaypointLos::update(const GuidanceInput& in, GuidanceOutput& out) {
  const Curve& curve = in.curve;
  Reference& ref = out.reference;
  const Eigen::Vector3d p = in.state.tool.translation();
  if (waypoints_.empty() || &curve != curve_ || curve.length() != curve_length_) sample_waypoints(curve);
  const double length = curve_length_;

  const Eigen::Vector3d direction = translation(p, ref);
  ref.progress = length > 0.0 ? std::clamp(ref.s_star / length, 0.0, 1.0) : 1.0;
  const Eigen::Vector3d end = waypoints_.back();
  const double to_go = std::max((end - p).norm(), length - ref.s_star);
  // |v| = k * distance inside the radius: exponential convergence onto the
  // last waypoint, which reaches any tolerance
  const DistanceField* field = in.world.field;  // declared in kInfo: the engine builds one
  const double d_obj = field != nullptr && !field->empty() ? field->distance(p) : kInf;  // [m]
  const double cruise = d_obj < d_safe_ ? v_min_ + (v_max_ - v_min_) * std::max(0.0, d_obj) / d_safe_ : v_max_;
  ref.v_ref = std::min(cruise, v_max_ / approach_radius_ * to_go) * direction;

  // A.2.2: on the rough path roll 0, pitch 0 and yaw atan2(y, x) (the tool
  // faces away from the base) or, as eq. A.9 is printed, arctan(y / x); on
  // the fine path the goal's angles (eq. 4.12). The difference of
  // principal-range angles wraps by 2 pi, as the thesis's did.
  const Eigen::Vector3d theta = roll_pitch_yaw(in.state.tool.rotation());
  const bool fine = to_go <= fine_distance_;
  const double yaw_d = yaw_arctan_ ? arctan_bearing(p) : std::atan2(p.y(), p.x());
  const Eigen::Vector3d theta_d =
      fine ? roll_pitch_yaw(in.goal_orientation.normalized().toRotationMatrix()) : Eigen::Vector3d(0.0, 0.0, yaw_d);
  const double gain = fine && gain_sqrt_progress_ ? k_w_ * std::sqrt(ref.progress) : k_w_;
  Eigen::Vector3d difference = theta_d - theta;
  if (wrap_difference_)
    for (int i = 0; i < 3; ++i) difference[i] = std::remainder(difference[i], 2.0 * M_PI);
  Eigen::Vector3d w = gain * difference;
  const double w_norm = w.norm();
  if (w_norm > w_max_) w *= w_max_ / w_norm;
  ref.w_ref = w;
  return GuidanceStatus::Ok;
}

VSNET_DEFINE_PLUGIN(WaypointLos, "waypoint_los", "1.0.0",
    "the thesis's obsolete appendix-A guidance: discrete waypoints (A.1.1), yaw atan2(y, x) (A.2.2)",
    kParams, /*needs_distance_field=*/true)

}  // namespace vsnet::plugins

// Guidance "goal_seek": ignores the path and heads straight for its end,
// speed-capped, slowing linearly inside a radius. Built outside the vsnet
// tree to show that find_package(vsnet) + vsnet_add_plugin() is enough.
#include <algorithm>
#include <cmath>

#include "vsnet/plugin/plugin_api.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr vsnet::ParamSpec kParams[] = {
    {.name = "v_max", .type = vsnet::ParamType::Number, .default_value = "0.1", .unit = "m/s",
     .min = 0.0, .max = kInf, .doc = "cruise speed of the tool"},
    {.name = "radius", .type = vsnet::ParamType::Number, .default_value = "0.05", .unit = "m",
     .min = 1e-4, .max = kInf, .doc = "within it the speed falls linearly to zero"},
    {.name = "k_w", .type = vsnet::ParamType::Number, .default_value = "1.0", .unit = "1/s",
     .min = 0.0, .max = kInf, .doc = "orientation gain"},
};

class GoalSeek : public vsnet::Guidance {
 public:
  explicit GoalSeek(const vsnet::Params& params)
      : v_max_(params.number("v_max")), radius_(params.number("radius")), k_w_(params.number("k_w")) {}
  void reset() override { s_star_ = 0.0; }
  vsnet::GuidanceStatus update(const vsnet::GuidanceInput& in, vsnet::GuidanceOutput& out) override {
    const vsnet::Curve& curve = in.curve;
    const vsnet::RobotState& state = in.state;
    const Eigen::Quaterniond& goal = in.goal_orientation;
    vsnet::Reference& ref = out.reference;
    const Eigen::Vector3d p = state.tool.translation();
    s_star_ = curve.closest(p, s_star_);
    ref.s_star = s_star_;
    ref.progress = curve.length() > 0 ? s_star_ / curve.length() : 1.0;
    ref.cross_track = curve.position(s_star_) - p;
    const Eigen::Vector3d to_end = curve.position(curve.length()) - p;
    const double d = to_end.norm();
    if (d > 1e-12) ref.v_ref = std::min(v_max_, v_max_ / radius_ * d) * to_end / d;
    Eigen::Quaterniond err = goal.normalized() * Eigen::Quaterniond(state.tool.rotation()).conjugate();
    if (err.w() < 0) err.coeffs() = -err.coeffs();
    const Eigen::AngleAxisd aa(err);
    ref.w_ref = k_w_ * aa.angle() * aa.axis();
    return vsnet::GuidanceStatus::Ok;
  }

 private:
  double v_max_, radius_, k_w_;
  double s_star_ = 0.0;
};

VSNET_DEFINE_PLUGIN(GoalSeek, "goal_seek", "0.1.0", "out-of-tree example: straight for the end of the path",
                    kParams)

}  // namespace

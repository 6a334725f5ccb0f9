#include "joint_track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vsnet::plugins {

namespace {

constexpr ParamSpec kParams[] = {
    {.name = "gain", .type = ParamType::Number, .default_value = "5", .unit = "1/s", .min = 0.0, .max = 1000.0,
     .doc = "position feedback k in dq_des = dq_ref + k (q_ref - q), which the tool twist follows"},
    {.name = "lag_start", .type = ParamType::Number, .default_value = "0.02", .unit = "rad", .min = 0.0,
     .max = 10.0, .doc = "tracking error (largest joint) from which the reference's clock slows"},
    {.name = "lag_stop", .type = ParamType::Number, .default_value = "0.1", .unit = "rad", .min = 1e-6,
     .max = 10.0, .doc = "tracking error at which the reference's clock stands"},
};

}  // namespace

JointTrack::JointTrack(const Params& params)
    : gain_(params.number("gain")), lag_start_(params.number("lag_start")), lag_stop_(params.number("lag_stop")) {
  if (!(lag_start_ < lag_stop_))
    throw ParamError("lag_stop", "must be larger than lag_start (" + params.text("lag_start") + " rad)");
}

GuidanceStatus JointTrack::update(const GuidanceInput& in, GuidanceOutput& out) {
  if (in.joint_reference == nullptr) {
    out.reason = "joint_track follows a joint reference; this trajectory gives none (use joint_profile)";
    return GuidanceStatus::Failed;
  }
  const JointReference& reference = *in.joint_reference;
  if (reference.parameter() != JointReference::Parameter::Time) {
    out.reason = "joint_track needs a time-parametrised joint reference (joint_profile)";
    return GuidanceStatus::Failed;
  }
  const RobotModel& model = in.robot.model;
  const RobotState& state = in.state;
  if (!started_) {
    started_ = true;
    last_t_ = state.t;
    clock_ = 0.0;
  }
  // the clock: real time while the arm keeps up, slower as it lags
  reference.evaluate(clock_, q_, dq_, ddq_);
  const double lag = (q_ - state.q).lpNorm<Eigen::Infinity>();
  const double rate = std::clamp((lag_stop_ - lag) / (lag_stop_ - lag_start_), 0.0, 1.0);
  clock_ = std::min(reference.end(), clock_ + rate * (state.t - last_t_));
  last_t_ = state.t;
  reference.evaluate(clock_, q_, dq_, ddq_);

  Reference& ref = out.reference;
  ref.q_ref = q_;
  ref.dq_ref = rate * dq_;
  dq_des_ = ref.dq_ref + gain_ * (q_ - state.q);
  model.forward_kinematics(state.q, poses_);
  model.jacobian(poses_, in.robot.tool.link, in.robot.tool.offset.translation(), J_);
  const Eigen::Matrix3d R = in.robot.base.linear();
  ref.v_ref = R * (J_.topRows<3>() * dq_des_);
  ref.w_ref = R * (J_.bottomRows<3>() * dq_des_);
  const double end = reference.end();
  ref.progress = end > 0.0 ? clock_ / end : 1.0;
  // the tool's closest point on the traced curve (warm-started), for the
  // cross-track error the run reports
  s_star_ = in.curve.closest(state.tool.translation(), has_s_star_ ? s_star_ : std::nan(""));
  has_s_star_ = true;
  ref.s_star = s_star_;
  ref.cross_track = in.curve.position(s_star_) - state.tool.translation();
  return GuidanceStatus::Ok;
}

VSNET_DEFINE_PLUGIN(JointTrack, "joint_track", "1.0.0",
    "follows a trajectory's joint reference q(t) on a clock that waits for a lagging arm; joint reference and "
    "tool twist out", kParams)

}  // namespace vsnet::plugins

#include "dls.h"

#include <algorithm>
#include <cmath>

#include "vsnet/model/limit_shaping.h"

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "lambda", .type = ParamType::Number, .default_value = "0.05", .unit = "",
     .min = 0.0, .max = kInf, .doc = "damping of the least-squares inverse"},
    params::kMargin,
    params::position_margin("0.005"),
};

}  // namespace

Dls::Dls(const Params& params)
    : lambda_(params.number("lambda")),
      margin_(params.number("margin")),
      position_margin_(params.number("position_margin")) {}

ControlStatus Dls::update(const ControllerInput& in, ControllerOutput& out) {
  // sizes and finiteness are the engine's guarantee (ControllerInput)
  const RobotState& state = in.state;
  const Jacobian& J = in.J;
  const std::vector<JointLimits>& limits = in.limits;
  const Eigen::Index n = J.cols();
  const double dt = in.dt;
  const Eigen::VectorXd& prev = state.dq_cmd_prev;
  const Eigen::VectorXd& prevprev = state.dq_cmd_prevprev;

  Eigen::Matrix<double, 6, 1> twist;
  twist << in.reference.v_ref, in.reference.w_ref;
  const Eigen::Matrix<double, 6, 6> A =
      J * J.transpose() + lambda_ * lambda_ * Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(twist);
  if (!dq.allFinite()) {
    out.reason = "the damped least-squares solve is not finite";
    return ControlStatus::Failed;
  }

  // velocity: scale the whole vector, so the tool keeps its direction
  double scale = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v = margin_ * limits[i].velocity;
    if (std::abs(dq[i]) > v) scale = std::min(scale, v / std::abs(dq[i]));
  }
  dq *= scale;
  // acceleration: scale the change, so a start from rest ramps every joint
  // together and the tool still moves along the commanded direction
  const Eigen::VectorXd change = dq - prev;
  scale = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = margin_ * limits[i].acceleration * dt;
    if (std::abs(change[i]) > a) scale = std::min(scale, a / std::abs(change[i]));
  }
  dq = prev + scale * change;

  // then per joint: the jerk bound, and the hard safety box (velocity and
  // position, each with the distance needed to stop accelerating or moving)
  ControlStatus status = ControlStatus::Ok;
  Eigen::VectorXd& dq_cmd = out.dq_cmd;
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimits& lim = limits[i];
    const JointBox b = joint_box(lim, lim.upper - position_margin_ - state.q[i],
                                 state.q[i] - (lim.lower + position_margin_), prev[i], prevprev[i],
                                 dt, margin_);
    if (b.reserve_used || b.jerk_conflict) {
      status = ControlStatus::Degraded;
      out.reason = "the limits' reserve was used to stay safe";
    }
    const double clamped = b.box.clamp(dq[i]);
    // braking for a position limit is a departure from the reference
    if ((dq[i] > b.safe.hi && b.braking_up && clamped < dq[i]) ||
        (dq[i] < b.safe.lo && b.braking_down && clamped > dq[i])) {
      status = ControlStatus::Degraded;
      out.reason = "braking for a position limit";
    }
    // the hard stop has the last word (limit_shaping.h: position over
    // acceleration and jerk when they conflict)
    dq_cmd[i] = keep_inside_position_limits(clamped, lim, state.q[i], dt);
    if (dq_cmd[i] != clamped) {
      status = ControlStatus::Degraded;
      out.reason = kPositionOverride;
    }
  }
  return status;
}

VSNET_DEFINE_PLUGIN(Dls, "dls", "1.0.0",
    "damped-least-squares resolved rate, shaped to the velocity, acceleration, jerk and position limits", kParams)

}  // namespace vsnet::plugins

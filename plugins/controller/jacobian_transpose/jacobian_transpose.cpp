#include "jacobian_transpose.h"

#include <algorithm>
#include <cmath>

#include "vsnet/model/limit_shaping.h"

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "gain_linear", .type = ParamType::Number, .default_value = "10", .unit = "rad/m^2",
     .min = 0.0, .max = kInf, .doc = "K on the linear rows: dq = K J^T v_ref"},
    {.name = "gain_angular", .type = ParamType::Number, .default_value = "1", .unit = "1/rad",
     .min = 0.0, .max = kInf, .doc = "K on the angular rows: dq += K J^T w_ref"},
    params::kMargin,
    params::position_margin("0.005"),
};

}  // namespace

JacobianTranspose::JacobianTranspose(const Params& params)
    : gain_linear_(params.number("gain_linear")),
      gain_angular_(params.number("gain_angular")),
      margin_(params.number("margin")),
      position_margin_(params.number("position_margin")) {}

ControlStatus JacobianTranspose::update(const ControllerInput& in, ControllerOutput& out) {
  // sizes and finiteness are the engine's guarantee (ControllerInput)
  const RobotState& state = in.state;
  const Jacobian& J = in.J;
  const std::vector<JointLimits>& limits = in.limits;
  const Eigen::Index n = J.cols();
  const double dt = in.dt;
  Eigen::Matrix<double, 6, 1> twist;
  twist << gain_linear_ * in.reference.v_ref, gain_angular_ * in.reference.w_ref;
  if (!twist.allFinite()) {
    out.reason = "the gains overflow the reference";
    return ControlStatus::Failed;
  }
  Eigen::VectorXd& dq_cmd = out.dq_cmd;
  dq_cmd.noalias() = J.transpose() * twist;

  // per joint: smoothness at a fraction of the limits, the rest kept as a
  // reserve, and the safety box (velocity and position, each with the
  // distance needed to stop accelerating or moving)
  ControlStatus status = ControlStatus::Ok;
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimits& lim = limits[i];
    const double prev = state.dq_cmd_prev[i];
    const double prevprev = state.dq_cmd_prevprev[i];
    const JointBox b = joint_box(lim, lim.upper - position_margin_ - state.q[i],
                                 state.q[i] - lim.lower - position_margin_, prev, prevprev, dt,
                                 margin_);
    if (b.reserve_used) {
      status = ControlStatus::Degraded;
      out.reason = "the limits' reserve was used to stay safe";
    }
    const double shaped = std::clamp(dq_cmd[i], b.box.lo, b.box.hi);
    // the hard stop has the last word (limit_shaping.h: position over
    // acceleration and jerk when they conflict)
    dq_cmd[i] = keep_inside_position_limits(shaped, lim, state.q[i], dt);
    if (dq_cmd[i] != shaped) {
      status = ControlStatus::Degraded;
      out.reason = kPositionOverride;
    }
  }
  return status;
}

VSNET_DEFINE_PLUGIN(JacobianTranspose, "jacobian_transpose", "1.0.0",
    "Jacobian-transpose control dq = K J^T [v_ref; w_ref] (eq. 1.5), shaped to the joint limits", kParams)

}  // namespace vsnet::plugins

#include "jacobian_transpose.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "gain_linear", .type = ParamType::Number, .default_value = "10", .unit = "rad/m^2",
     .min = 0.0, .max = kInf, .doc = "K on the linear rows: dq = K J^T v_ref"},
    {.name = "gain_angular", .type = ParamType::Number, .default_value = "1", .unit = "1/rad",
     .min = 0.0, .max = kInf, .doc = "K on the angular rows: dq += K J^T w_ref"},
    {.name = "margin", .type = ParamType::Number, .default_value = "0.95", .unit = "",
     .min = 0.01, .max = 1.0, .doc = "fraction of the velocity, acceleration and jerk limits used"},
    {.name = "position_margin", .type = ParamType::Number, .default_value = "0.005", .unit = "rad",
     .min = 0.0, .max = kInf, .doc = "distance kept from each joint position limit"},
};

// Largest speed towards a limit d away that still stops at deceleration a
// reached at jerk j (no braking this tick nor while it builds up).
double braking_speed(double d, double a, double j, double dt) {
  if (d <= 0.0) return 0.0;
  if (!std::isfinite(a)) return d / dt;
  const double lag = dt + (std::isfinite(j) ? a / j : 0.0);
  return std::min(d / dt, a * (std::sqrt(lag * lag + 2.0 * d / a) - lag));
}

// Highest command from which the acceleration can return to zero at jerk j
// before the velocity passes v.
double ramp_speed(double v, double prev, double j, double dt) {
  if (!std::isfinite(j) || !std::isfinite(v) || prev >= v) return v;
  const double k = 1.0 / (2.0 * j * dt * dt);
  return std::min(v, prev + (std::sqrt(1.0 + 4.0 * k * (v - prev)) - 1.0) / (2.0 * k));
}

}  // namespace

JacobianTranspose::JacobianTranspose(const Params& params)
    : gain_linear_(params.number("gain_linear")),
      gain_angular_(params.number("gain_angular")),
      margin_(params.number("margin")),
      position_margin_(params.number("position_margin")) {}

ControlStatus JacobianTranspose::update(const ControllerInput& in, Eigen::VectorXd& dq_cmd) {
  if (in.state == nullptr || in.reference == nullptr || in.J == nullptr || in.limits == nullptr) {
    return ControlStatus::Failed;
  }
  const RobotState& state = *in.state;
  const Jacobian& J = *in.J;
  const std::vector<JointLimits>& limits = *in.limits;
  const Eigen::Index n = J.cols();
  const double dt = in.dt;
  if (n == 0 || state.q.size() != n || static_cast<Eigen::Index>(limits.size()) != n ||
      !(dt > 0.0) || !std::isfinite(dt)) {
    return ControlStatus::Failed;
  }
  Eigen::Matrix<double, 6, 1> twist;
  twist << gain_linear_ * in.reference->v_ref, gain_angular_ * in.reference->w_ref;
  if (!twist.allFinite() || !J.allFinite() || !state.q.allFinite()) return ControlStatus::Failed;
  dq_cmd.resize(n);
  dq_cmd.noalias() = J.transpose() * twist;

  ControlStatus status = ControlStatus::Ok;
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimits& lim = limits[i];
    const double prev = state.dq_cmd_prev.size() == n ? state.dq_cmd_prev[i] : 0.0;
    const double prevprev = state.dq_cmd_prevprev.size() == n ? state.dq_cmd_prevprev[i] : 0.0;
    // smoothness at a fraction of the limits, the rest kept as a reserve
    auto smooth = [&](double f, double& lo, double& hi) {
      const double a = f * lim.acceleration * dt, j = f * lim.jerk * dt * dt;
      const double centre = 2.0 * prev - prevprev;
      lo = std::max(prev - a, centre - j);
      hi = std::min(prev + a, centre + j);
      if (lo > hi) {  // the previous commands broke the acceleration limit: follow the jerk
        lo = centre - j;
        hi = centre + j;
      }
    };
    const double a = margin_ * lim.acceleration, j = margin_ * lim.jerk;
    const double safe_hi = std::min(
        ramp_speed(margin_ * lim.velocity, prev, j, dt),
        braking_speed(lim.upper - position_margin_ - state.q[i], a, j, dt));
    const double safe_lo = -std::min(
        ramp_speed(margin_ * lim.velocity, -prev, j, dt),
        braking_speed(state.q[i] - lim.lower - position_margin_, a, j, dt));
    double lo, hi;
    smooth(margin_, lo, hi);
    double box_lo = std::max(lo, safe_lo), box_hi = std::min(hi, safe_hi);
    if (box_lo > box_hi) {
      // smoothness and safety disagree: the full limits are the reserve, and
      // failing those, the smooth command nearest to safe
      smooth(1.0, lo, hi);
      box_lo = std::max(lo, safe_lo);
      box_hi = std::min(hi, safe_hi);
      if (box_lo > box_hi) box_lo = box_hi = hi < safe_lo ? hi : lo;
      status = ControlStatus::Degraded;
    }
    dq_cmd[i] = std::clamp(dq_cmd[i], box_lo, box_hi);
  }
  return status;
}

static constexpr PluginInfo kInfo = make_plugin_info<JacobianTranspose>(
    "jacobian_transpose", "1.0.0",
    "Jacobian-transpose control dq = K J^T [v_ref; w_ref] (eq. 1.5), shaped to the joint limits",
    kParams);

}  // namespace vsnet::plugins

VSNET_PLUGIN(vsnet::plugins::kInfo)

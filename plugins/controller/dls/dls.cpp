#include "dls.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamSpec kParams[] = {
    {.name = "lambda", .type = ParamType::Number, .default_value = "0.05", .unit = "",
     .min = 0.0, .max = kInf, .doc = "damping of the least-squares inverse"},
    {.name = "margin", .type = ParamType::Number, .default_value = "0.95", .unit = "",
     .min = 0.01, .max = 1.0, .doc = "fraction of the velocity, acceleration and jerk limits used"},
    {.name = "position_margin", .type = ParamType::Number, .default_value = "0.005", .unit = "rad",
     .min = 0.0, .max = kInf, .doc = "distance kept from each joint position limit"},
};

// Largest speed towards a position limit `d` away that can still stop in
// time at deceleration a, reached at jerk j. Conservatively no braking happens
// during this tick nor while the deceleration builds up (tau = a / j):
// v (dt + tau) + v^2 / (2a) <= d.
double braking_speed(double d, double a, double j, double dt) {
  if (d <= 0.0) return 0.0;
  if (!std::isfinite(a)) return d / dt;
  const double lag = dt + (std::isfinite(j) ? a / j : 0.0);
  return std::min(d / dt, a * (std::sqrt(lag * lag + 2.0 * d / a) - lag));
}

// Highest next command x from which the acceleration (x - prev) / dt can
// still be brought back to zero at jerk j before the velocity passes v:
// x + ((x - prev) / dt)^2 / (2 j) <= v. Without this a joint accelerating
// into its velocity limit overshoots it by a^2 / (2 j).
double ramp_speed(double v, double prev, double j, double dt) {
  if (!std::isfinite(j) || !std::isfinite(v) || prev >= v) return v;
  const double k = 1.0 / (2.0 * j * dt * dt);
  const double y = (std::sqrt(1.0 + 4.0 * k * (v - prev)) - 1.0) / (2.0 * k);
  return std::min(v, prev + y);
}

struct Interval {
  double lo, hi;
  bool empty() const { return lo > hi; }
  double clamp(double v) const { return std::min(std::max(v, lo), hi); }
};

// Acceleration and jerk bounds on the next command, at a fraction of the limits.
Interval smooth_interval(const JointLimits& lim, double prev, double prevprev, double dt,
                         double fraction, bool& conflict) {
  const double a = fraction * lim.acceleration * dt;
  const double j = fraction * lim.jerk * dt * dt;
  const Interval acc{prev - a, prev + a};
  const double centre = 2.0 * prev - prevprev;  // constant acceleration
  const Interval jerk{centre - j, centre + j};
  const Interval both{std::max(acc.lo, jerk.lo), std::min(acc.hi, jerk.hi)};
  conflict = both.empty();
  // Empty only when the previous acceleration already broke its limit; then a
  // jump in acceleration (a jerk violation) is the worse fault, so follow the
  // jerk bound back into range.
  return conflict ? jerk : both;
}

}  // namespace

Dls::Dls(const Params& params)
    : lambda_(params.number("lambda")),
      margin_(params.number("margin")),
      position_margin_(params.number("position_margin")) {}

ControlStatus Dls::update(const ControllerInput& in, Eigen::VectorXd& dq_cmd) {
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
  // before the first command the previous ones are zero, given or not
  auto previous = [n](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return v.size() == n ? v : Eigen::VectorXd::Zero(n);
  };
  const Eigen::VectorXd prev = previous(state.dq_cmd_prev);
  const Eigen::VectorXd prevprev = previous(state.dq_cmd_prevprev);

  Eigen::Matrix<double, 6, 1> twist;
  twist << in.reference->v_ref, in.reference->w_ref;
  if (!twist.allFinite() || !J.allFinite() || !state.q.allFinite() || !prev.allFinite() ||
      !prevprev.allFinite()) {
    return ControlStatus::Failed;
  }
  const Eigen::Matrix<double, 6, 6> A =
      J * J.transpose() + lambda_ * lambda_ * Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(twist);
  if (!dq.allFinite()) return ControlStatus::Failed;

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
  dq_cmd.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimits& lim = limits[i];
    const double v = margin_ * lim.velocity;
    const double a = margin_ * lim.acceleration;
    const double j = margin_ * lim.jerk;
    const double up = braking_speed(lim.upper - position_margin_ - state.q[i], a, j, dt);
    const double down = braking_speed(state.q[i] - (lim.lower + position_margin_), a, j, dt);
    const double v_up = ramp_speed(v, prev[i], j, dt);
    const double v_down = ramp_speed(v, -prev[i], j, dt);
    const Interval safe{-std::min(v_down, down), std::min(v_up, up)};

    bool conflict = false;
    Interval smooth = smooth_interval(lim, prev[i], prevprev[i], dt, margin_, conflict);
    Interval box{std::max(smooth.lo, safe.lo), std::min(smooth.hi, safe.hi)};
    if (box.empty()) {
      // The margin is the reserve for exactly this: smoothness and safety
      // disagree at the margined limits, so try the full ones; if they still
      // disagree, get as close to safe as the full limits allow.
      smooth = smooth_interval(lim, prev[i], prevprev[i], dt, 1.0, conflict);
      box = {std::max(smooth.lo, safe.lo), std::min(smooth.hi, safe.hi)};
      if (box.empty()) box = smooth.hi < safe.lo ? Interval{smooth.hi, smooth.hi}
                                                 : Interval{smooth.lo, smooth.lo};
      status = ControlStatus::Degraded;
    }
    if (conflict) status = ControlStatus::Degraded;
    const double clamped = box.clamp(dq[i]);
    // braking for a position limit is a departure from the reference
    if ((dq[i] > safe.hi && up < v_up && clamped < dq[i]) ||
        (dq[i] < safe.lo && down < v_down && clamped > dq[i])) {
      status = ControlStatus::Degraded;
    }
    dq_cmd[i] = clamped;
  }
  return status;
}

static constexpr PluginInfo kInfo = make_plugin_info<Dls>(
    "dls", "1.0.0",
    "damped-least-squares resolved rate, shaped to the velocity, acceleration, jerk and position limits",
    kParams);

}  // namespace vsnet::plugins

VSNET_PLUGIN(vsnet::plugins::kInfo)

#include "qp_soft.h"

#include <algorithm>
#include <cmath>

namespace vsnet::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPositionGuard = 1e-6;  // [rad]
constexpr double kStaticRow = 1e-6;      // [m/rad] |n' J_p| below this: a pair no joint can move

constexpr ParamSpec kParams[] = {
    {.name = "gamma", .type = ParamType::Number, .default_value = "1", .unit = "s^2/m^2",
     .min = 1e-9, .max = kInf, .doc = "weight of the linear velocity error |v - v_ref|^2"},
    {.name = "kappa", .type = ParamType::Number, .default_value = "1", .unit = "s^2/rad^2",
     .min = 0.0, .max = kInf, .doc = "weight of the angular velocity error (times sqrt(progress) in sqrt_progress mode)"},
    {.name = "kappa_mode", .type = ParamType::String, .default_value = "sqrt_progress",
     .choices = "constant|sqrt_progress", .doc = "kappa constant, or kappa * sqrt(progress) (eq. 4.13)"},
    {.name = "kappa_min", .type = ParamType::Number, .default_value = "0.001", .unit = "s^2/rad^2",
     .min = 1e-9, .max = kInf, .doc = "floor on the effective kappa: keeps Q positive definite at progress 0"},
    {.name = "mu", .type = ParamType::Number, .default_value = "0.002", .unit = "s^2/rad^2",
     .min = 1e-9, .max = kInf, .doc = "weight of |qdot|^2"},
    {.name = "mu_joints", .type = ParamType::Vector, .default_value = "[]", .unit = "s^2/rad^2",
     .min = 1e-9, .max = kInf, .doc = "per-joint weights of qdot_i^2 (thesis 6.4, footnote 4); [] = mu for all"},
    {.name = "joint_term", .type = ParamType::String, .default_value = "exponential",
     .choices = "exponential|quadratic|none",
     .doc = "joint-limit term: eq. 4.42, the q_mid term of eq. 4.35, or none"},
    {.name = "chi", .type = ParamType::Number, .default_value = "1", .unit = "",
     .min = 0.0, .max = kInf, .doc = "weight of the joint-limit term"},
    {.name = "lambda", .type = ParamType::Number, .default_value = "8", .unit = "1/rad",
     .min = 0.0, .max = kInf, .doc = "steepness of the exponential joint term"},
    {.name = "c", .type = ParamType::Number, .default_value = "1000", .unit = "",
     .min = 0.0, .max = kInf, .doc = "scale of the exponential joint term"},
    {.name = "chi_off_fraction", .type = ParamType::Number, .default_value = "0.1", .unit = "",
     .min = 0.0, .max = 1.0,
     .doc = "chi falls linearly to zero over this final fraction of the trajectory (6.4.1)"},
    {.name = "epsilon", .type = ParamType::Number, .default_value = "0.95", .unit = "",
     .min = 0.01, .max = 1.0, .doc = "safety factor on the limits (eq. 4.33)"},
    {.name = "epsilon_mode", .type = ParamType::String, .default_value = "limits",
     .choices = "limits|thesis",
     .doc = "limits: scale the velocity, acceleration and jerk limits; thesis: scale the final box (eq. 4.33)"},
    {.name = "position_bound", .type = ParamType::String, .default_value = "thesis",
     .choices = "thesis|braking",
     .doc = "thesis: (q_max - q) / dt (eq. 4.23); braking: also slow enough to stop before the limit"},
    params::position_margin("0"),
    {.name = "failure_ticks", .type = ParamType::Integer, .default_value = "200", .unit = "",
     .min = 1, .max = 1e9, .doc = "consecutive braking ticks after which the controller reports failure"},
    {.name = "collision_avoidance", .type = ParamType::String, .default_value = "velocity_damper",
     .choices = "none|velocity_damper",
     .doc = "whole-arm avoidance: none (the thesis) or a velocity damper per link-obstacle pair (NEO)"},
    {.name = "d_i", .type = ParamType::Number, .default_value = "0.3", .unit = "m",
     .min = 1e-3, .max = 0.5, .doc = "influence distance: pairs nearer than this get a damper (at most the engine's 0.5 m cutoff)"},
    {.name = "d_s", .type = ParamType::Number, .default_value = "0.05", .unit = "m",
     .min = 0.0, .max = 0.5, .doc = "stopping distance: a link never approaches an obstacle nearer than this"},
    {.name = "d_i_planned", .type = ParamType::Number, .default_value = "0.1", .unit = "m",
     .min = 1e-3, .max = 0.5,
     .doc = "influence distance while the guidance gives a joint reference (a plan certified for the whole arm)"},
    {.name = "d_s_planned", .type = ParamType::Number, .default_value = "0.001", .unit = "m",
     .min = 0.0, .max = 0.5,
     .doc = "stopping distance while tracking such a plan: below the plan's own certified margin, so it is let through"},
    {.name = "xi", .type = ParamType::Number, .default_value = "1", .unit = "",
     .min = 1e-6, .max = kInf, .doc = "damper gain: allowed approach speed xi (d - d_s) / (d_i - d_s)"},
    {.name = "max_pairs", .type = ParamType::Integer, .default_value = "32", .unit = "",
     .min = 1, .max = 1000, .doc = "damper rows in the QP: the nearest pairs inside d_i"},
    {.name = "joint_weight", .type = ParamType::Number, .default_value = "10", .unit = "s^2/rad^2",
     .min = 0.0, .max = kInf,
     .doc = "weight of |qdot - dq_ref - joint_gain (q_ref - q)|^2 when the guidance gives a joint reference"},
    {.name = "joint_gain", .type = ParamType::Number, .default_value = "5", .unit = "1/s",
     .min = 0.0, .max = 1000.0, .doc = "position feedback of the joint reference term"},
    {.name = "slack_weight", .type = ParamType::Number, .default_value = "10000", .unit = "s/m",
     .min = 1e-6, .max = kInf, .doc = "w of the damper slack's penalty w (delta + delta^2): above every multiplier, so delta is 0 when feasible"},
};

}  // namespace

QpSoft::QpSoft(const Params& params)
    : gamma_(params.number("gamma")),
      kappa_(params.number("kappa")),
      kappa_min_(params.number("kappa_min")),
      mu_(params.number("mu")),
      mu_joints_(params.vector("mu_joints")),
      chi_(params.number("chi")),
      lambda_(params.number("lambda")),
      c_(params.number("c")),
      chi_off_fraction_(params.number("chi_off_fraction")),
      epsilon_(params.number("epsilon")),
      position_margin_(params.number("position_margin")),
      failure_ticks_(params.integer("failure_ticks")),
      collision_avoidance_(params.string("collision_avoidance") == "none"
                               ? CollisionAvoidance::None
                               : CollisionAvoidance::VelocityDamper),
      d_i_(params.number("d_i")),
      d_s_(params.number("d_s")),
      d_i_planned_(params.number("d_i_planned")),
      d_s_planned_(params.number("d_s_planned")),
      xi_(params.number("xi")),
      max_pairs_(params.integer("max_pairs")),
      slack_weight_(params.number("slack_weight")),
      joint_weight_(params.number("joint_weight")),
      joint_gain_(params.number("joint_gain")) {
  if (collision_avoidance_ == CollisionAvoidance::VelocityDamper && !(d_s_ < d_i_)) {
    throw ParamError("d_s", "must be smaller than d_i (" + params.text("d_i") + " m), got " +
                                params.text("d_s") + " m");
  }
  if (collision_avoidance_ == CollisionAvoidance::VelocityDamper && !(d_s_planned_ < d_i_planned_)) {
    throw ParamError("d_s_planned", "must be smaller than d_i_planned (" + params.text("d_i_planned") +
                                        " m), got " + params.text("d_s_planned") + " m");
  }
  const std::string& term = params.string("joint_term");
  joint_term_ = term == "quadratic" ? JointTerm::Quadratic
                : term == "none"    ? JointTerm::None
                                    : JointTerm::Exponential;
  kappa_mode_ = params.string("kappa_mode") == "constant" ? KappaMode::Constant
                                                          : KappaMode::SqrtProgress;
  epsilon_mode_ = params.string("epsilon_mode") == "thesis" ? EpsilonMode::Thesis
                                                            : EpsilonMode::Limits;
  position_bound_ = params.string("position_bound") == "braking" ? PositionBound::Braking
                                                                 : PositionBound::Thesis;
}

void QpSoft::reset() {
  brake_ticks_ = 0;
  solver_.clear_warm_start();
}

void QpSoft::resize(int n) {
  n_ = n;
  // the damper rows are there every tick (unused ones read 0 <= 1) so that
  // the solver never reallocates and the warm start keeps its meaning
  const bool dampers = collision_avoidance_ == CollisionAvoidance::VelocityDamper;
  const int vars = 6 + n + (dampers ? 1 : 0), rows = dampers ? max_pairs_ : 0;
  qp_.resize(vars, 6, rows);
  qp_.A_eq.leftCols<6>().setIdentity();
  if (dampers) {
    // the slack: delta >= 0 at cost w (delta + delta^2), in 1/2 x'Hx + f'x
    qp_.H(6 + n, 6 + n) = 2.0 * slack_weight_;
    qp_.f[6 + n] = slack_weight_;
    qp_.lb[6 + n] = 0.0;
    qp_.A_in.col(6 + n).setZero();
    qp_.b_in.setOnes();
  }
  row_.resize(n);
  solver_.reserve(vars, 6, rows);
  solver_.clear_warm_start();
}

void QpSoft::fill_dampers(const std::vector<ProximityPair>& pairs, double d_i, double d_s) {
  const int n = n_;
  int k = 0;
  for (const ProximityPair& p : pairs) {
    if (k == max_pairs_) break;
    // nearest first; a malformed pair (wrong size, NaN) is skipped, not trusted
    if (!(p.distance < d_i)) continue;
    if (p.J_point.cols() != n || !p.J_point.allFinite() || !p.normal.allFinite() ||
        !std::isfinite(p.distance) || !p.obstacle_velocity.allFinite()) {
      continue;
    }
    // d' = n' (J_p qdot - v_o); the damper bounds the approach speed -d',
    // so an obstacle coming at the link (n' v_o > 0) tightens the bound and
    // past d_i - (d_i - d_s) n' v_o / xi makes the link give way (NEO)
    row_.noalias() = -(p.normal.transpose() * p.J_point);
    // no command moves this point along n (the base, link 1 against a
    // horizontal normal): the row is a constant, and one that cannot hold
    // would only take the shared slack from every other row
    if (row_.lpNorm<Eigen::Infinity>() < kStaticRow) continue;
    qp_.A_in.block(k, 6, 1, n) = row_;
    qp_.A_in(k, 6 + n) = -1.0;
    qp_.b_in[k] = xi_ * (p.distance - d_s) / (d_i - d_s) - p.normal.dot(p.obstacle_velocity);
    ++k;
  }
  // rows that were used last tick and are not now go back to 0 <= 1
  for (int r = k; r < active_pairs_; ++r) {
    qp_.A_in.row(r).setZero();
    qp_.b_in[r] = 1.0;
  }
  active_pairs_ = k;
}

QpSoft::Interval QpSoft::box(const JointLimits& lim, double q, double prev, double prevprev,
                             double dt) const {
  // trap 1 of the thesis: scaling the final box by epsilon (eq. 4.33) pulls a
  // moving joint's whole interval towards zero, which itself breaks the
  // acceleration limit; by default the margin goes on the limits instead
  const double s = epsilon_mode_ == EpsilonMode::Limits ? epsilon_ : 1.0;
  const double v = s * lim.velocity, a = s * lim.acceleration, j = s * lim.jerk;
  // the guard keeps q + qdot dt off the limit itself, where rounding would cross it
  const double guard = position_margin_ + kPositionGuard;
  const double upper = lim.upper - guard, lower = lim.lower + guard;
  Interval b{-kInf, kInf};
  if (position_bound_ == PositionBound::Braking) {
    // planned at half the deceleration: the curve assumes the deceleration is
    // there after a/j, and the jerk-limited reality needs the slack
    b = {-braking_speed(q - lower, 0.5 * a, j, dt), braking_speed(upper - q, 0.5 * a, j, dt)};
  } else {
    b = {(lower - q) / dt, (upper - q) / dt};  // binds one tick before the limit (4.4.3)
  }
  b.lo = std::max(b.lo, -ramp_speed(v, -prev, j, dt));
  b.hi = std::min(b.hi, ramp_speed(v, prev, j, dt));
  b.lo = std::max({b.lo, prev - dt * a, 2.0 * prev - prevprev - dt * dt * j});
  b.hi = std::min({b.hi, prev + dt * a, 2.0 * prev - prevprev + dt * dt * j});
  if (epsilon_mode_ == EpsilonMode::Thesis) {
    // eq. 4.33, kept inside the unscaled box so that it never commands past a limit
    b = {std::max(b.lo, epsilon_ * b.lo), std::min(b.hi, epsilon_ * b.hi)};
  }
  return b;
}

double QpSoft::brake(const JointLimits& lim, double prev, double prevprev, double dt) const {
  bool conflict = false;
  const Interval smooth = smooth_interval(lim, prev, prevprev, dt, 1.0, conflict);
  const Interval velocity{-ramp_speed(lim.velocity, -prev, lim.jerk, dt),
                          ramp_speed(lim.velocity, prev, lim.jerk, dt)};
  const Interval both{std::max(smooth.lo, velocity.lo), std::min(smooth.hi, velocity.hi)};
  if (both.empty()) return nearest_to(smooth, velocity);
  return both.clamp(0.0);
}

ControlStatus QpSoft::update(const ControllerInput& in, ControllerOutput& out) {
  // sizes and finiteness are the engine's guarantee (ControllerInput)
  const RobotState& state = in.state;
  const Reference& ref = in.reference;
  const Jacobian& J = in.J;
  const std::vector<JointLimits>& limits = in.limits;
  const int n = static_cast<int>(J.cols());
  const double dt = in.dt;
  if (!mu_joints_.empty() && static_cast<int>(mu_joints_.size()) != n) {
    out.reason = "mu_joints has " + std::to_string(mu_joints_.size()) + " entries for " +
                 std::to_string(n) + " joints";
    return ControlStatus::Failed;
  }
  auto prev = [&](int i) { return state.dq_cmd_prev[i]; };
  auto prevprev = [&](int i) { return state.dq_cmd_prevprev[i]; };
  if (n != n_) resize(n);
  Eigen::VectorXd& dq_cmd = out.dq_cmd;

  // cost: the solver minimises 1/2 z'Hz + f'z, the thesis z'Qz + q0'z: H = 2Q
  const double progress = std::clamp(ref.progress, 0.0, 1.0);
  const double kappa = std::max(
      kappa_min_, kappa_mode_ == KappaMode::SqrtProgress ? kappa_ * std::sqrt(progress) : kappa_);
  // chi fades out over the final part of the path, where the arm works close
  // to objects and a joint correction would ignore them (6.4.1)
  double chi = chi_;
  if (chi_off_fraction_ > 0.0) chi *= std::clamp((1.0 - progress) / chi_off_fraction_, 0.0, 1.0);
  else if (progress >= 1.0) chi = 0.0;
  for (int k = 0; k < 3; ++k) {
    qp_.H(k, k) = 2.0 * gamma_;
    qp_.H(3 + k, 3 + k) = 2.0 * kappa;
    qp_.f[k] = -2.0 * gamma_ * ref.v_ref[k];
    qp_.f[3 + k] = -2.0 * kappa * ref.w_ref[k];
  }
  qp_.A_eq.middleCols(6, n) = -J;

  // the engine guarantees q_ref and dq_ref empty or n entries each
  const bool tracks_joints = ref.q_ref.size() == n && ref.dq_ref.size() == n && joint_weight_ > 0.0;
  // a plan certified for the whole arm passes the dampers at its own small
  // distances; a tool-only path gets the full stopping distance
  if (collision_avoidance_ == CollisionAvoidance::VelocityDamper) {
    if (tracks_joints) fill_dampers(in.proximity, d_i_planned_, d_s_planned_);
    else fill_dampers(in.proximity, d_i_, d_s_);
  }
  bool box_empty = false;
  for (int i = 0; i < n; ++i) {
    const JointLimits& lim = limits[i];
    const double q = state.q[i];
    const double mu = mu_joints_.empty() ? mu_ : mu_joints_[i];
    double h = 2.0 * mu, g = 0.0;
    if (joint_term_ == JointTerm::Exponential && std::isfinite(lim.lower) &&
        std::isfinite(lim.upper)) {
      // eq. 4.42: the first-order change of c (e^-lambda(q - q_min) + e^-lambda(q_max - q))
      // over one tick at qdot; positive near q_max, negative near q_min
      g = c_ * lambda_ * dt *
          (std::exp(-lambda_ * (lim.upper - q)) - std::exp(-lambda_ * (q - lim.lower)));
    } else if (joint_term_ == JointTerm::Quadratic && std::isfinite(lim.lower) &&
               std::isfinite(lim.upper)) {
      // eq. 4.35: |q + dt qdot - q_mid|^2 expanded in qdot
      const double mid = 0.5 * (lim.lower + lim.upper);
      h += 2.0 * chi * dt * dt;
      g = 2.0 * dt * (q - mid);
    }
    double f = chi * g;
    if (tracks_joints) {
      // the joint reference (whole-arm plans): rho |qdot - dq_des|^2
      const double dq_des = ref.dq_ref[i] + joint_gain_ * (ref.q_ref[i] - q);
      h += 2.0 * joint_weight_;
      f -= 2.0 * joint_weight_ * dq_des;
    }
    qp_.H(6 + i, 6 + i) = h;
    qp_.f[6 + i] = f;
    const Interval b = box(lim, q, prev(i), prevprev(i), dt);
    box_empty = box_empty || !(b.lo <= b.hi) || b.lo == kInf || b.hi == -kInf;  // NaN too
    qp_.lb[6 + i] = b.lo;
    qp_.ub[6 + i] = b.hi;
  }

  if (!box_empty && solver_.solve(qp_) == qp::QpStatus::Optimal) {
    // the solver meets the bounds to its tolerance; clamp the rounding away
    for (int i = 0; i < n; ++i) {
      dq_cmd[i] = std::clamp(solver_.x()[6 + i], qp_.lb[6 + i], qp_.ub[6 + i]);
    }
    if (dq_cmd.allFinite()) {
      brake_ticks_ = 0;
      return ControlStatus::Ok;
    }
  }
  // trap 3: the intervals do not intersect (or the solve failed): brake,
  // with the hard stop having the last word (limit_shaping.h: position over
  // acceleration and jerk when they conflict, as the thesis bound's late
  // braking makes them)
  bool overridden = false;
  for (int i = 0; i < n; ++i) {
    const double braking = brake(limits[i], prev(i), prevprev(i), dt);
    dq_cmd[i] = keep_inside_position_limits(braking, limits[i], state.q[i], dt);
    overridden = overridden || dq_cmd[i] != braking;
  }
  solver_.clear_warm_start();
  if (++brake_ticks_ > failure_ticks_) {
    out.reason = "braking for more than failure_ticks (" + std::to_string(failure_ticks_) + ") ticks";
    return ControlStatus::Failed;
  }
  out.reason = overridden ? std::string("braking: ") + kPositionOverride
               : box_empty ? "braking: a joint's limits leave no command"
                           : "braking: the QP has no solution";
  return ControlStatus::Degraded;
}

VSNET_DEFINE_PLUGIN(QpSoft, "qp_soft", "1.2.0",
    "the thesis's soft QP motion controller: velocity tracking, joint-limit term, boxed limits, "
    "whole-arm velocity dampers", kParams)

}  // namespace vsnet::plugins

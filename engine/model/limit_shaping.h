#pragma once
// Shaping one joint's next velocity command to its limits, shared by the
// controllers (dls, jacobian_transpose, qp_soft). Every command is a joint
// velocity [rad/s] held for one tick of dt [s]; `prev` and `prevprev` are the
// two commands before it (zero before the first). The acceleration and jerk
// of the commanded sequence are its first and second differences over dt.
//
// All functions are plain arithmetic on doubles, evaluated in a fixed order:
// a controller that calls them gets bit for bit what it computed inline.

#include <algorithm>

#include "vsnet/model/robot_model.h"

namespace vsnet {

/// A closed interval [lo, hi] on one joint's next command [rad/s].
struct CommandInterval {
  double lo, hi;
  /// lo > hi; an interval with a NaN end is not empty.
  bool empty() const { return lo > hi; }
  /// v moved into the interval (meant for a non-empty one).
  double clamp(double v) const { return std::min(std::max(v, lo), hi); }
};

/// Largest speed [rad/s] towards a position limit `d` [rad] away from which
/// the joint can still stop in time at deceleration `a` [rad/s^2], reached at
/// jerk `j` [rad/s^3]. Conservatively no braking happens during this tick nor
/// while the deceleration builds up (tau = a / j):
///   v (dt + tau) + v^2 / (2a) <= d,
/// and never more than d / dt (the limit itself within one tick). 0 at or
/// past the limit; an infinite `a` or `j` drops its term.
double braking_speed(double d, double a, double j, double dt);

/// Highest next command x [rad/s] from which the acceleration (x - prev) / dt
/// can still be brought back to zero at jerk `j` [rad/s^3] before the
/// velocity passes `v` [rad/s]:
///   x + ((x - prev) / dt)^2 / (2 j) <= v.
/// Without it a joint accelerating into its velocity limit overshoots it by
/// a^2 / (2 j) (or its box later turns empty). For the lower side call it
/// mirrored: -ramp_speed(v, -prev, j, dt). Returns v when `prev` is already
/// at or above v, or when v or j is infinite.
double ramp_speed(double v, double prev, double j, double dt);

/// The acceleration and jerk bounds on the next command [rad/s], at
/// `fraction` of the joint's acceleration and jerk limits: within
/// fraction * acceleration * dt of prev, and within fraction * jerk * dt^2 of
/// the constant-acceleration extrapolation 2 prev - prevprev. When the two
/// do not intersect `conflict` is set. Below the full limits (fraction < 1)
/// that happens after previous commands used the reserve, and the interval
/// at the full limits is returned. At the full limits it happens only after
/// the previous commands broke the acceleration limit, which only a stop
/// forced by a position limit does (keep_inside_position_limits); then the
/// acceleration interval alone is returned. The joint was stopped at its limit: keeping
/// its velocity continuous keeps it there, where following the jerk bound
/// would carry on the stop's acceleration and fling the joint back off the
/// limit at up to its velocity limit. The jerk limit is broken once instead.
CommandInterval smooth_interval(const JointLimits& lim, double prev, double prevprev, double dt,
                                double fraction, bool& conflict);

/// The next commands [rad/s] that keep the joint inside its position limits
/// at the next tick, q + x dt in [lower, upper]: the hard stops themselves,
/// without any margin. It holds 0 whenever q is inside.
inline CommandInterval position_interval(const JointLimits& lim, double q, double dt) {
  return {(lim.lower - q) / dt, (lim.upper - q) / dt};
}

/// The last word on one joint's next command [rad/s], applied by every
/// controller after its own shaping: `command` moved into position_interval,
/// then into the velocity limit. A command shaped by joint_box (or any
/// command that keeps the acceleration and jerk limits where some command
/// could keep them together with the position and velocity limits) is
/// returned unchanged. Otherwise the limits conflict, and the position limit
/// wins over the acceleration and jerk limits: it is a hard mechanical stop
/// (driving into it is a collision of the arm with itself, on the real Panda
/// a reflex stop at best), while the joint stopped at it from a command too
/// late to brake smoothly breaks a limit of the command signal, which the
/// engine's limit monitor counts. The velocity limit wins over the position
/// limit only when q is already past it by more than velocity * dt (the
/// command then goes back at the velocity limit). The caller reports a
/// changed command as Degraded.
/// The reason a controller gives for a command keep_inside_position_limits changed.
inline constexpr const char* kPositionOverride =
    "a position limit overrode the acceleration and jerk limits (too late to brake smoothly)";

inline double keep_inside_position_limits(double command, const JointLimits& lim, double q, double dt) {
  const double inside = position_interval(lim, q, dt).clamp(command);
  return std::min(std::max(inside, -lim.velocity), lim.velocity);
}

/// The point of `smooth` nearest to `safe` when the two are disjoint
/// (smooth.hi below safe.lo, or else smooth.lo above safe.hi): the smooth
/// command that departs least from safe.
inline double nearest_to(const CommandInterval& smooth, const CommandInterval& safe) {
  return smooth.hi < safe.lo ? smooth.hi : smooth.lo;
}

/// One joint's shaped box, as the dls and jacobian_transpose controllers
/// build it (see joint_box).
struct JointBox {
  CommandInterval box;   // the next command must lie in here
  CommandInterval safe;  // the velocity and position part of it
  // braking for the position limit binds tighter than the velocity ramp
  bool braking_up = false, braking_down = false;
  // smoothness and safety disagreed at `margin` of the limits: the full
  // limits were used (the reserve), and failing those the smooth command
  // nearest to safe
  bool reserve_used = false;
  // the previous commands broke the acceleration limit (smooth_interval)
  bool jerk_conflict = false;
};

/// The box for one joint's next command: the smoothness interval
/// (smooth_interval at `margin`) intersected with the safety interval, the
/// velocity limit approached along ramp_speed and the position limits along
/// braking_speed, all at `margin` (a fraction, <= 1) of the velocity,
/// acceleration and jerk limits. `to_upper`, `to_lower` [rad]: the room left
/// to the upper and lower position limits (the caller's position margin
/// already taken off), >= 0 inside. When smoothness and safety disagree the
/// margin is the reserve for exactly this: the full limits are tried, and if
/// those still disagree the box is the single smooth command nearest to safe.
JointBox joint_box(const JointLimits& lim, double to_upper, double to_lower, double prev,
                   double prevprev, double dt, double margin);

}  // namespace vsnet

#include "vsnet/model/limit_shaping.h"

#include <cmath>

namespace vsnet {

double braking_speed(double d, double a, double j, double dt) {
  if (d <= 0.0) return 0.0;
  if (!std::isfinite(a)) return d / dt;
  const double lag = dt + (std::isfinite(j) ? a / j : 0.0);
  return std::min(d / dt, a * (std::sqrt(lag * lag + 2.0 * d / a) - lag));
}

double ramp_speed(double v, double prev, double j, double dt) {
  if (!std::isfinite(j) || !std::isfinite(v) || prev >= v) return v;
  const double k = 1.0 / (2.0 * j * dt * dt);
  const double y = (std::sqrt(1.0 + 4.0 * k * (v - prev)) - 1.0) / (2.0 * k);
  return std::min(v, prev + y);
}

namespace {

struct SmoothBounds {
  CommandInterval acc, both;  // the acceleration interval, and it with the jerk interval
};

SmoothBounds smooth_bounds(const JointLimits& lim, double prev, double prevprev, double dt, double fraction) {
  const double a = fraction * lim.acceleration * dt;
  const double j = fraction * lim.jerk * dt * dt;
  const CommandInterval acc{prev - a, prev + a};
  const double centre = 2.0 * prev - prevprev;  // constant acceleration
  const CommandInterval jerk{centre - j, centre + j};
  return {acc, {std::max(acc.lo, jerk.lo), std::min(acc.hi, jerk.hi)}};
}

}  // namespace

CommandInterval smooth_interval(const JointLimits& lim, double prev, double prevprev, double dt,
                                double fraction, bool& conflict) {
  const SmoothBounds at_fraction = smooth_bounds(lim, prev, prevprev, dt, fraction);
  conflict = at_fraction.both.empty();
  if (!conflict) return at_fraction.both;
  // previous commands that kept the full limits (the reserve used) always
  // leave commands that keep them; only the fraction conflicts
  if (fraction < 1.0) {
    const SmoothBounds full = smooth_bounds(lim, prev, prevprev, dt, 1.0);
    if (!full.both.empty()) return full.both;
  }
  return at_fraction.acc;
}

JointBox joint_box(const JointLimits& lim, double to_upper, double to_lower, double prev,
                   double prevprev, double dt, double margin) {
  const double v = margin * lim.velocity;
  const double a = margin * lim.acceleration;
  const double j = margin * lim.jerk;
  const double up = braking_speed(to_upper, a, j, dt);
  const double down = braking_speed(to_lower, a, j, dt);
  const double v_up = ramp_speed(v, prev, j, dt);
  const double v_down = ramp_speed(v, -prev, j, dt);

  JointBox out;
  out.safe = {-std::min(v_down, down), std::min(v_up, up)};
  out.braking_up = up < v_up;
  out.braking_down = down < v_down;
  const CommandInterval& safe = out.safe;
  CommandInterval smooth = smooth_interval(lim, prev, prevprev, dt, margin, out.jerk_conflict);
  out.box = {std::max(smooth.lo, safe.lo), std::min(smooth.hi, safe.hi)};
  if (out.box.empty()) {
    smooth = smooth_interval(lim, prev, prevprev, dt, 1.0, out.jerk_conflict);
    out.box = {std::max(smooth.lo, safe.lo), std::min(smooth.hi, safe.hi)};
    if (out.box.empty()) {
      const double nearest = nearest_to(smooth, safe);
      out.box = {nearest, nearest};
    }
    out.reserve_used = true;
  }
  return out;
}

}  // namespace vsnet

#pragma once
// Guidance "pursuit": head for the curve point a lookahead ahead of the
// closest point, at a capped speed that falls linearly to zero at the end;
// rotate towards the goal orientation proportionally, capped.

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class Pursuit : public Guidance {
 public:
  explicit Pursuit(const Params& params);
  void reset() override { has_s_star_ = false; }
  GuidanceStatus update(const GuidanceInput& input, GuidanceOutput& out) override;

 private:
  double lookahead_;        // [m] along the curve, ahead of s*
  double v_max_;            // [m/s]
  double approach_radius_;  // [m] inside it the speed falls linearly to 0
  double k_w_;              // [1/s] orientation gain
  double w_max_;            // [rad/s]
  bool has_s_star_ = false;
  double s_star_ = 0.0;     // [m] last closest point: the warm start of the next
};

}  // namespace vsnet::plugins

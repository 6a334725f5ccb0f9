#pragma once
// Guidance "los" (thesis 4.3): line-of-sight steering onto the curve,
// v_ref = |v| normalise(c1 v_e(s*) + t(s* + lookahead)) (eq. 4.11), with the
// speed from the distance field (4.3.1.3), a final-approach slow-down, an
// optional curvature bound (chapter 7), and w_ref = kappa(s) * orientation
// error (eq. 4.12-4.13). Reads the curve only through the Curve interface.

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class Los : public Guidance {
 public:
  enum class SpeedProfile { Linear, Exponential };
  enum class OrientationError { Quaternion, Euler };
  enum class OrientationGain { SqrtProgress, Constant };
  enum class SStarMethod { Search, BruteForce };

  explicit Los(const Params& params);
  void reset() override { has_s_star_ = false; }
  GuidanceStatus update(const GuidanceInput& input, GuidanceOutput& out) override;

  /// [m/s] the speed the obstacle distance d [m] allows (4.3.1.3).
  double obstacle_speed(double d) const;
  /// [rad] the orientation error, goal relative to tool, as a world-frame vector.
  Eigen::Vector3d orientation_error(const Eigen::Quaterniond& tool, const Eigen::Quaterniond& goal) const;

 private:
  double brute_force_closest(const Curve& curve, const Eigen::Vector3d& p) const;

  double lookahead_;          // [m] the tangent is taken this far ahead of s*
  double c1_;                 // [1/m] weight of the cross-track vector
  double v_max_, v_min_;      // [m/s]
  double d_safe_;             // [m] full speed beyond this distance to the nearest obstacle
  SpeedProfile profile_;
  double exponential_rate_;   // [1] shape of the exponential profile
  double approach_radius_;    // [m] final slow-down radius
  double max_lateral_accel_;  // [m/s^2] 0 = no curvature bound
  double curvature_preview_;  // [m] the curvature bound looks this far ahead
  OrientationError orientation_error_;
  OrientationGain orientation_gain_;
  double k_w_;                // [1/s]
  double w_max_;              // [rad/s]
  SStarMethod s_star_method_;
  double brute_force_step_;   // [m]

  bool has_s_star_ = false;
  double s_star_ = 0.0;       // [m] the warm start of the next search
};

}  // namespace vsnet::plugins

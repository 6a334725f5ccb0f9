#pragma once
// Guidance "waypoint_los": the thesis's obsolete, pre-spline guidance of its
// appendix A, kept to rerun its experiments 5.4 and B as it ran them:
// translation after A.1.1 (toward the next discrete waypoint, blended into
// the next segment inside a circle of acceptance), rotation after A.2.2
// (roll 0, pitch 0, yaw atan2(y, x) or, as eq. A.9 prints it, arctan(y / x)
// on the rough path; the goal's Euler angles on the fine path), both as
// Euler-angle differences that wrap at pi.

#include "vsnet/plugin/plugin_api.h"

#include <vector>

namespace vsnet::plugins {

class WaypointLos : public Guidance {
 public:
  explicit WaypointLos(const Params& params);
  void reset() override { waypoints_.clear(); }
  GuidanceStatus update(const GuidanceInput& input, GuidanceOutput& out) override;

 private:
  void sample_waypoints(const Curve& curve);
  Eigen::Vector3d translation(const Eigen::Vector3d& p, Reference& ref) const;

  double waypoint_spacing_;   // [m] the curve is read as discrete waypoints this far apart
  double acceptance_radius_;  // [m] circle of acceptance around each waypoint (A.1.1)
  double v_max_;              // [m/s] beyond d_safe of every obstacle
  double v_min_;              // [m/s] at an obstacle (4.3.1.3's linear profile)
  double d_safe_;             // [m]
  double approach_radius_;    // [m] inside it the speed falls linearly to 0
  double fine_distance_;      // [m] the last this much of the path is the fine path (A.2.2)
  double k_w_;                // [1/s] orientation gain
  bool gain_sqrt_progress_;   // fine path: kappa(s) = k_w sqrt(s*/L) (eq. 4.13), else k_w
  double w_max_;              // [rad/s]
  bool wrap_difference_;      // each Euler difference brought into (-pi, pi]: no 2 pi jumps
  bool yaw_arctan_;           // rough-path yaw arctan(y / x) (eq. A.9 as printed), else atan2(y, x)
  std::vector<Eigen::Vector3d> waypoints_;  // [m] world; empty until the first update
  std::vector<double> waypoint_s_;          // [m] arc length of each waypoint on the curve
  double curve_length_ = -1.0;              // [m] of the curve the waypoints came from
  const Curve* curve_ = nullptr;            // that curve (a replan may give another)
};

}  // namespace vsnet::plugins

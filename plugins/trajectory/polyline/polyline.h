#pragma once
// Trajectory "polyline": the planner's waypoints joined by straight segments,
// parametrised by arc length. Not C1 at the corners (the tangent jumps, the
// second derivative is zero): the baseline that shows what smoothing buys.

#include <vector>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet::plugins {

class PolylineCurve : public Curve {
 public:
  PolylineCurve(double window, double relock_distance)
      : window_(window), relock_distance_(relock_distance) {}
  /// Drops consecutive duplicate points; false when `points` is empty.
  bool assign(const std::vector<Eigen::Vector3d>& points);

  double length() const override { return s_.empty() ? 0.0 : s_.back(); }
  Eigen::Vector3d position(double s) const override;
  Eigen::Vector3d tangent(double s) const override;
  Eigen::Vector3d second_derivative(double s) const override;
  double closest(const Eigen::Vector3d& p, double hint_s) const override;

 private:
  // index i of the segment [s_[i], s_[i+1]] holding s (clamped)
  std::size_t segment(double s) const;
  // closest point on segment i restricted to arc lengths [lo, hi]; returns s, sets squared distance
  double project(std::size_t i, const Eigen::Vector3d& p, double lo, double hi, double& d2) const;

  double window_;           // [m] half-width of the search window around the hint
  double relock_distance_;  // [m] how much closer a point outside the window must be to jump there
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> s_;   // [m] arc length at each point
};

class Polyline : public Trajectory {
 public:
  explicit Polyline(const Params& params);
  PlanStatus build(const TrajectoryInput& input, TrajectoryOutput& out) override;
  const Curve& curve() const { return curve_; }

 private:
  PolylineCurve curve_;
};

}  // namespace vsnet::plugins

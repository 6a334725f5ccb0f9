#pragma once
// Trajectory "relaxed_bspline" (thesis 4.2.2-4.2.3): the planner's waypoints
// as the control polygon of a relaxed uniform cubic B-spline, C2, through the
// first and last waypoint, parametrised by arc length, with a warm-started
// closest-point search.

#include "relaxed_bspline_curve.h"

namespace vsnet::plugins {

class RelaxedBSpline : public Trajectory {
 public:
  explicit RelaxedBSpline(const Params& params);
  PlanStatus build(const TrajectoryInput& input, TrajectoryOutput& out) override;
  const Curve& curve() const { return curve_; }

 private:
  RelaxedBSplineCurve curve_;
};

}  // namespace vsnet::plugins

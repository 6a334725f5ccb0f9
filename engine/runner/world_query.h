#pragma once
// The engine's WorldQuery (plugin_api.h): whole-arm clearance of a joint
// configuration and certified-free joint-space motions, over the exact
// capsule-obstacle distances of the ClearanceMonitor.

#include <string>
#include <vector>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/sim/monitors.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class ClearanceWorldQuery final : public WorldQuery {
 public:
  /// `model` must outlive the query; `base` is world <- robot root.
  ClearanceWorldQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                      const std::vector<Obstacle>& obstacles);

  double clearance(const Eigen::VectorXd& q) const override;
  bool config_free(const Eigen::VectorXd& q, double margin) const override;
  /// Certified steps from qa towards qb: at s with clearance c the next
  /// (c - margin) / sum_i |qb_i - qa_i| r_i of the segment is free. False at
  /// the first sample below the margin, or after kMaxSteps steps (a motion
  /// grazing the margin cannot be certified in finitely many steps).
  bool motion_free(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, double margin) const override;
  std::string closest_pair(const Eigen::VectorXd& q) const override;

  /// [m] r_i per joint: a bound on the distance of every collision-shape
  /// point downstream of joint i from its axis, for every configuration
  /// ([m/m] = 1 for a prismatic joint). The sum of the link offsets along
  /// the chain plus each shape's bounding radius: loose, never too small.
  const std::vector<double>& reach() const { return reach_; }
  /// Clearance evaluations by motion_free so far (for tests and benchmarks).
  long long evaluations() const { return evaluations_; }

  static constexpr int kMaxSteps = 100000;

 private:
  const Clearance& evaluate(const Eigen::VectorXd& q) const;

  const RobotModel& model_;
  mutable ClearanceMonitor monitor_;  // warm starts only: the answers are exact either way
  mutable Poses poses_;
  mutable long long evaluations_ = 0;
  std::vector<double> reach_;
};

}  // namespace vsnet

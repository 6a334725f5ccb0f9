#pragma once
// The engine's proximity service for whole-arm avoidance: every (link,
// obstacle) pair closer than a cutoff, with the closest points and the
// Jacobian of the link's point (ControllerInput::proximity).

#include <vector>

#include <Eigen/Geometry>

#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/plugin/plugin_api.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class ProximityQuery {
 public:
  /// The default cutoff is wider than any damper's influence distance (NEO
  /// uses 0.3 m); controllers filter the pairs by their own.
  static constexpr double kDefaultCutoff = 0.5;  // [m]

  ProximityQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                 const std::vector<Obstacle>& obstacles, double cutoff = kDefaultCutoff);

  /// `root_poses`: every link in the robot's root frame (forward_kinematics).
  /// Fills `pairs` with one entry per (link, obstacle) within the cutoff, the
  /// link's nearest shape against the obstacle's nearest shape, sorted by
  /// distance; reuses the vector's storage.
  void update(const Poses& root_poses, std::vector<ProximityPair>& pairs);

  double cutoff() const { return cutoff_; }

 private:
  struct RobotShape {
    int link = 0;
    Shape shape;  // link frame
  };
  struct ObstacleBounds {
    Eigen::AlignedBox3d box;               // of every shape of the obstacle, world
    std::vector<Eigen::AlignedBox3d> shape_boxes;
  };

  const RobotModel& model_;
  Eigen::Isometry3d base_;
  const std::vector<Obstacle>& obstacles_;
  double cutoff_;
  std::vector<RobotShape> robot_;
  std::vector<ObstacleBounds> bounds_;
  Jacobian scratch_;
};

}  // namespace vsnet

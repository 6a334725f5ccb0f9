#pragma once
// The moving obstacles of a run (the scenario's `motion` blocks): their true
// poses at any time, which the simulated world and the monitors follow, and
// the net's view of them, which a camera (the `perception` block) refreshes
// at its frame rate, each frame seen `latency_s` after it was taken.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "vsnet/plugin/plugin_api.h"
#include "vsnet/scenario/scenario.h"
#include "vsnet/world/motion.h"
#include "vsnet/world/obstacle.h"

namespace vsnet {

class MovingWorld {
 public:
  explicit MovingWorld(const Scenario& scenario);

  /// Whether any obstacle moves; without, nothing here ever changes.
  bool active() const { return !moving_.empty(); }
  /// The indices of the moving obstacles, in scenario order.
  const std::vector<int>& moving() const { return moving_; }
  /// world <- obstacle `index`'s t = 0 pose, at time t [s] (the truth).
  Eigen::Isometry3d displacement(int index, double t) const {
    return motions_[static_cast<std::size_t>(index)].displacement(t);
  }
  const ObstacleMotion& motion(int index) const { return motions_[static_cast<std::size_t>(index)]; }

  /// [s] when the newest camera frame usable at t was taken: frames are
  /// taken at k / rate_hz and usable latency_s later; before the first is
  /// usable the net knows the scene as loaded (frame 0).
  double frame_time(double t) const;
  /// The net's view at t: sets each moving obstacle's pose in `poses` to
  /// its true pose at frame_time(t). True when a new frame arrived that
  /// moved something (the caller then bumps WorldView::version).
  bool perceive(double t, std::vector<ObstaclePose>& poses);

  /// `obstacles` (as loaded, t = 0) with each moving obstacle's shapes at
  /// `poses` (for rebuilding the distance field from the net's view).
  std::vector<Obstacle> placed(const std::vector<Obstacle>& obstacles,
                               const std::vector<ObstaclePose>& poses) const;

 private:
  std::vector<ObstacleMotion> motions_;
  std::vector<int> moving_;
  double rate_hz_, latency_s_;
  long long frame_ = 0;  // the frame the view shows
};

}  // namespace vsnet

#include "vsnet/runner/moving_world.h"

#include <cmath>

#include "vsnet/runner/world_setup.h"

namespace vsnet {

MovingWorld::MovingWorld(const Scenario& scenario)
    : motions_(build_motions(scenario)),
      rate_hz_(scenario.perception.rate_hz),
      latency_s_(scenario.perception.latency_s) {
  for (std::size_t i = 0; i < scenario.world.obstacles.size(); ++i)
    if (scenario.world.obstacles[i].moves()) moving_.push_back(static_cast<int>(i));
}

double MovingWorld::frame_time(double t) const {
  // 1e-9: t = k * dt lands on a frame boundary without rounding below it
  const double frames = std::floor((t - latency_s_) * rate_hz_ + 1e-9);
  return frames > 0.0 ? frames / rate_hz_ : 0.0;
}

bool MovingWorld::perceive(double t, std::vector<ObstaclePose>& poses) {
  const double frames = std::floor((t - latency_s_) * rate_hz_ + 1e-9);
  const long long frame = frames > 0.0 ? static_cast<long long>(frames) : 0;
  if (frame == frame_) return false;
  frame_ = frame;
  const double seen = static_cast<double>(frame) / rate_hz_;
  bool changed = false;
  for (int index : moving_) {
    const Eigen::Isometry3d pose = displacement(index, seen);
    ObstaclePose& view = poses[static_cast<std::size_t>(index)];
    // a held pose interpolated at another instant may differ in its last
    // bits: below 1 nm and 1 nrad nothing moved
    const double moved = (pose.translation() - view.pose.translation()).norm();
    const double turned = Eigen::AngleAxisd(view.pose.linear().transpose() * pose.linear()).angle();
    if (moved > 1e-9 || turned > 1e-9) changed = true;
    view.pose = pose;
  }
  return changed;
}

std::vector<Obstacle> MovingWorld::placed(const std::vector<Obstacle>& obstacles,
                                          const std::vector<ObstaclePose>& poses) const {
  std::vector<Obstacle> out = obstacles;
  for (int index : moving_)
    for (Shape& s : out[static_cast<std::size_t>(index)].shapes)
      s.pose = poses[static_cast<std::size_t>(index)].pose * s.pose;
  return out;
}

}  // namespace vsnet

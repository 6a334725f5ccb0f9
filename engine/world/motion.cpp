#include "vsnet/world/motion.h"

#include <algorithm>
#include <cmath>

namespace vsnet {

ObstacleMotion::ObstacleMotion(const Eigen::Isometry3d& start, std::vector<Key> keys) {
  start_.t = 0.0;
  start_.position = start.translation();
  start_.orientation = Eigen::Quaterniond(start.linear()).normalized();
  keys_.reserve(keys.size() + 1);
  keys_.push_back(start_);
  for (Key& k : keys) {
    k.orientation.normalize();
    keys_.push_back(k);
  }
}

Eigen::Isometry3d ObstacleMotion::pose_at(double t) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (keys_.empty()) return pose;
  const Key* from = &keys_.front();
  const Key* to = from;
  if (t >= keys_.back().t) {
    from = to = &keys_.back();
  } else if (t > keys_.front().t) {
    // the first key later than t, and the one before it
    const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                       [](double time, const Key& k) { return time < k.t; });
    to = &*next;
    from = &*(next - 1);
  }
  const double span = to->t - from->t;
  const double a = span > 0.0 ? std::clamp((t - from->t) / span, 0.0, 1.0) : 0.0;
  pose.translation() = (1.0 - a) * from->position + a * to->position;
  // Eigen's slerp takes the shorter arc
  pose.linear() = from->orientation.slerp(a, to->orientation).toRotationMatrix();
  return pose;
}

Eigen::Isometry3d ObstacleMotion::displacement(double t) const {
  if (keys_.empty()) return Eigen::Isometry3d::Identity();
  return pose_at(t) * pose_at(0.0).inverse();
}

double ObstacleMotion::point_speed(double t, double reach) const {
  if (keys_.size() < 2 || t >= keys_.back().t || t < 0.0) return 0.0;
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double time, const Key& k) { return time < k.t; });
  const Key& to = *next;
  const Key& from = *(next - 1);
  const double span = to.t - from.t;
  const double linear = (to.position - from.position).norm() / span;
  const double angular = from.orientation.angularDistance(to.orientation) / span;  // [rad/s]
  return linear + angular * reach;
}

}  // namespace vsnet

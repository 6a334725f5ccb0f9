#include "vsnet/sim/ssm.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vsnet/geometry/gjk.h"

namespace vsnet {

double stopping_time(const std::vector<JointLimits>& limits, const Eigen::VectorXd& dq) {
  double T = 0.0;
  for (std::size_t i = 0; i < limits.size() && static_cast<Eigen::Index>(i) < dq.size(); ++i) {
    const double v = std::abs(dq[static_cast<Eigen::Index>(i)]);
    if (v == 0.0) continue;
    const double a = limits[i].acceleration, j = limits[i].jerk;
    if (!(a > 0.0) || !std::isfinite(a)) continue;  // no braking limit known: instant
    T = std::max(T, v / a + (std::isfinite(j) && j > 0.0 ? a / j : 0.0));
  }
  return T;
}

double ssm_speed_scale(const SsmParams& params, double separation, double stop_time,
                       double full_speed, double margin) {
  const double at_rest = params.protective_distance(0.0, stop_time) + margin;
  const double at_full = params.protective_distance(full_speed, stop_time) + margin;
  if (!(separation > at_rest)) return 0.0;
  return std::clamp((separation - at_rest) / (at_full - at_rest), 0.0, 1.0);
}

SeparationMonitor::SeparationMonitor(const RobotModel& model, const Eigen::Isometry3d& base,
                                     const std::vector<Obstacle>& obstacles)
    : model_(model), base_(base), obstacles_(obstacles) {
  for (std::size_t o = 0; o < obstacles.size(); ++o)
    if (obstacles[o].movable) entries_.push_back({static_cast<int>(o)});
  nearest_.distance = std::numeric_limits<double>::infinity();
}

double SeparationMonitor::point_speed(int link, const Eigen::Vector3d& point,
                                      const Eigen::Vector3d& towards,
                                      const Eigen::VectorXd& dq) const {
  // the velocity of a point fixed on `link`: every joint above it adds
  // dq_j z_j x (p - o_j) (revolute) or dq_j z_j (prismatic)
  const std::vector<Link>& links = model_.links();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = link; i >= 0; i = links[i].parent) {
    const Link& l = links[i];
    if (l.joint < 0) continue;
    const Eigen::Vector3d z = world_[i].linear() * l.axis;
    v += dq[l.joint] * (l.prismatic ? z : Eigen::Vector3d(z.cross(point - world_[i].translation())));
  }
  return std::max(0.0, v.dot(towards));
}

void SeparationMonitor::set_world(const Poses& root_poses) {
  world_.resize(root_poses.size());
  for (std::size_t i = 0; i < root_poses.size(); ++i) world_[i] = base_ * root_poses[i];
  nearest_ = Entry{};
  nearest_.distance = std::numeric_limits<double>::infinity();
}

const std::vector<SeparationMonitor::Entry>& SeparationMonitor::update(
    const Poses& root_poses, const Eigen::VectorXd& dq,
    const std::vector<ProximityQuery::ObstacleNearest>& nearest) {
  set_world(root_poses);
  for (Entry& e : entries_) {
    const ProximityQuery::ObstacleNearest& n = nearest[static_cast<std::size_t>(e.obstacle)];
    e.distance = n.distance;
    e.link = n.link;
    // as the pass over every shape pair leaves an obstacle without shapes
    if (n.link >= 0) e.point_robot = n.point_robot;
    e.robot_speed = e.link >= 0 ? point_speed(e.link, e.point_robot, -n.normal, dq) : 0.0;
    if (e.distance < nearest_.distance) nearest_ = e;
  }
  return entries_;
}

const std::vector<SeparationMonitor::Entry>& SeparationMonitor::update(
    const Poses& root_poses, const Eigen::VectorXd& dq, const std::vector<ObstaclePose>& poses) {
  set_world(root_poses);
  const std::vector<Link>& links = model_.links();
  for (Entry& e : entries_) {
    e.distance = std::numeric_limits<double>::infinity();
    Eigen::Vector3d towards = Eigen::Vector3d::Zero();
    const Eigen::Isometry3d& placed = poses[static_cast<std::size_t>(e.obstacle)].pose;
    for (const Shape& loaded : obstacles_[static_cast<std::size_t>(e.obstacle)].shapes) {
      Shape other = loaded;
      other.pose = placed * loaded.pose;
      for (std::size_t l = 0; l < links.size(); ++l) {
        for (const Shape& s : links[l].collision) {
          DistanceResult d;
          if (s.type == Shape::Type::Capsule || s.type == Shape::Type::Sphere) {
            d = capsule_shape(to_capsule(s, world_[l]), other);
          } else {
            Shape robot_shape = s;
            robot_shape.pose = world_[l] * s.pose;
            d = gjk_distance(robot_shape, other);
          }
          if (d.distance < e.distance) {
            e.distance = d.distance;
            e.link = static_cast<int>(l);
            e.point_robot = d.point_a;
            towards = -d.normal;  // the normal points from the obstacle to the robot
          }
        }
      }
    }
    e.robot_speed = e.link >= 0 ? point_speed(e.link, e.point_robot, towards, dq) : 0.0;
    if (e.distance < nearest_.distance) nearest_ = e;
  }
  return entries_;
}

}  // namespace vsnet

#include "vsnet/runner/world_query.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vsnet {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// [m] the largest distance of a point of `shape` from its parent frame's origin.
double bounding_radius(const Shape& shape) {
  const double centre = shape.pose.translation().norm();
  switch (shape.type) {
    case Shape::Type::Sphere: return centre + shape.radius;
    case Shape::Type::Capsule: return centre + 0.5 * shape.length + shape.radius;
    case Shape::Type::Cylinder: return centre + std::hypot(0.5 * shape.length, shape.radius);
    case Shape::Type::Box: return centre + 0.5 * shape.size.norm();
  }
  return kInf;
}

// [m] the largest travel of a prismatic joint from its zero, which adds to
// the distance of everything downstream of it.
double prismatic_travel(const RobotModel& model, int link) {
  const Link& l = model.links()[link];
  if (!l.prismatic || l.joint < 0) return 0.0;
  const JointLimits& lim = model.limits()[l.joint];
  return std::max(std::abs(lim.lower), std::abs(lim.upper));
}

// r_i of every joint: for each link downstream of joint i (its own link
// included), the link offsets along the chain from joint i plus the
// bounding radius of each collision shape. Triangle inequality: a bound on
// the distance from joint i's origin, hence from its axis, at any q.
std::vector<double> joint_reach(const RobotModel& model) {
  const std::vector<Link>& links = model.links();
  std::vector<double> reach(model.dof(), 0.0);
  for (int i = 0; i < model.dof(); ++i) {
    const int joint_link = model.joint_links()[i];
    if (links[joint_link].prismatic) {
      reach[i] = 1.0;  // a prismatic joint moves every downstream point by |dq_i| exactly
      continue;
    }
    // links are ordered parents before children: one pass gives each
    // descendant its chain distance from joint i's origin
    std::vector<double> chain(links.size(), -1.0);
    chain[joint_link] = 0.0;
    for (std::size_t k = joint_link + 1; k < links.size(); ++k) {
      const int parent = links[k].parent;
      if (parent < 0 || chain[parent] < 0.0) continue;
      chain[k] = chain[parent] + links[k].origin.translation().norm() + prismatic_travel(model, static_cast<int>(k));
    }
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (chain[k] < 0.0) continue;
      for (const Shape& s : links[k].collision) reach[i] = std::max(reach[i], chain[k] + bounding_radius(s));
    }
  }
  return reach;
}

}  // namespace

ClearanceWorldQuery::ClearanceWorldQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                                         const std::vector<Obstacle>& obstacles)
    : model_(model), monitor_(model, base, obstacles), reach_(joint_reach(model)) {}

const Clearance& ClearanceWorldQuery::evaluate(const Eigen::VectorXd& q) const {
  model_.forward_kinematics(q, poses_);
  return monitor_.update(poses_);
}

double ClearanceWorldQuery::clearance(const Eigen::VectorXd& q) const { return evaluate(q).distance; }

bool ClearanceWorldQuery::config_free(const Eigen::VectorXd& q, double margin) const {
  return clearance(q) >= margin;
}

bool ClearanceWorldQuery::motion_free(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                      double margin) const {
  // [m] per unit of the segment parameter s: no shape point moves faster
  double speed = 0.0;
  for (int i = 0; i < model_.dof(); ++i) speed += std::abs(qb[i] - qa[i]) * reach_[i];
  if (!std::isfinite(speed)) return false;
  double s = 0.0;
  for (int step = 0; step < kMaxSteps; ++step) {
    const Eigen::VectorXd q = qa + s * (qb - qa);
    const double c = clearance(q);
    ++evaluations_;
    if (!(c >= margin)) return false;  // NaN too
    if (c == kInf || speed == 0.0) return true;
    // every point moves at most (c - margin) over the next ds: still >= margin
    s += (c - margin) / speed;
    if (s >= 1.0) return true;
  }
  return false;
}

std::string ClearanceWorldQuery::closest_pair(const Eigen::VectorXd& q) const {
  const Clearance& c = evaluate(q);
  if (c.obstacle_index < 0 || !std::isfinite(c.distance)) return "";
  return c.link + " / " + c.obstacle;
}

}  // namespace vsnet

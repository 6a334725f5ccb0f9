#include "vsnet/sim/proximity.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "vsnet/geometry/gjk.h"

namespace vsnet {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

ProximityQuery::ProximityQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                               const std::vector<Obstacle>& obstacles, bool ground, double cutoff)
    : model_(model), base_(base), obstacles_(obstacles), ground_(ground), cutoff_(cutoff) {
  const std::vector<Link>& links = model.links();
  for (std::size_t l = 0; l < links.size(); ++l)
    for (const Shape& s : links[l].collision)
      robot_.push_back({static_cast<int>(l), s,
                        s.type == Shape::Type::Capsule || s.type == Shape::Type::Sphere});

  // a link's height is fixed when every joint above it turns about a vertical
  // axis or slides horizontally; both keep vertical axes vertical, so the
  // world axes at q = 0 decide it for every configuration
  ground_link_.assign(links.size(), 1);
  const Poses rest = model.forward_kinematics(Eigen::VectorXd::Zero(model.dof()));
  std::vector<std::uint8_t> fixed_height(links.size(), 1);
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Link& link = links[l];
    bool fixed = link.parent < 0 || fixed_height[link.parent];
    if (link.joint >= 0 && fixed) {
      const Eigen::Vector3d axis = (base.linear() * rest[l].linear() * link.axis).normalized();
      const double vertical = std::abs(axis.z());
      fixed = link.prismatic ? vertical < 1e-9 : vertical > 1.0 - 1e-9;
    }
    fixed_height[l] = fixed;
    ground_link_[l] = !fixed;
  }

  // one tree per obstacle over its shapes (an octomap has thousands of boxes)
  for (const Obstacle& o : obstacles) {
    for (const Shape& s : o.shapes) items_.push_back({s, world_aabb(s), s.pose});
    trees_.push_back({});
  }
  forest_.reserve(2 * items_.size() + 1);
  int first = 0;
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const int count = static_cast<int>(obstacles[o].shapes.size());
    trees_[o].first = first;
    if (count > 0) trees_[o].root = forest_.build(items_, first, count);
    first += count;
  }
  warm_.assign(robot_.size() * obstacles.size(), -1);
}

void ProximityQuery::set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement) {
  const Obstacle& o = obstacles_[obstacle];
  const Tree& tree = trees_[obstacle];
  if (!o.movable || tree.root < 0) return;
  for (int i = tree.first; i < tree.first + static_cast<int>(o.shapes.size()); ++i) {
    items_[i].shape.pose = displacement * items_[i].start_pose;
    items_[i].box = world_aabb(items_[i].shape);
  }
  forest_.refit(tree.root, items_);
}

ProximityQuery::Posed ProximityQuery::pose_shape(const RobotShape& rs,
                                                 const Eigen::Isometry3d& link_world) const {
  Posed p;
  p.shape = rs.shape;
  p.shape.pose = link_world * rs.shape.pose;
  if (rs.capsule) {
    p.capsule = to_capsule(rs.shape, link_world);
    p.box = capsule_aabb(p.capsule);
  } else {
    p.box = world_aabb(p.shape);
  }
  return p;
}

DistanceResult ProximityQuery::distance(const RobotShape& rs, const Posed& p,
                                        const Shape& other) const {
  // robot boxes and cylinders have no closed form here: GJK
  return rs.capsule ? capsule_shape(p.capsule, other) : gjk_distance(p.shape, other);
}

DistanceResult ProximityQuery::ground_distance(const RobotShape& rs, const Posed& p) const {
  if (rs.capsule) return capsule_ground(p.capsule);
  // a 1 km slab under z = 0 stands in for the half space
  const Shape slab = Shape::box(Eigen::Vector3d(1e3, 1e3, 1e3),
                                Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -500.0)));
  return gjk_distance(p.shape, slab);
}

void ProximityQuery::record(std::vector<ProximityPair>& pairs, std::size_t& count, int link,
                            int obstacle, const DistanceResult& d) {
  // one entry per (link, obstacle): a link with two shapes keeps its nearer;
  // a link's shapes come one after another, so its entries are the last ones
  ProximityPair* slot = nullptr;
  for (std::size_t i = count; i-- > 0 && pairs[i].link == link;)
    if (pairs[i].obstacle == obstacle) slot = &pairs[i];
  if (slot != nullptr && slot->distance <= d.distance) return;
  if (slot == nullptr) {
    if (count == pairs.size()) pairs.emplace_back();
    slot = &pairs[count++];
  }
  slot->link = link;
  slot->obstacle = obstacle;
  slot->distance = d.distance;
  slot->point_robot = d.point_a;
  slot->point_obstacle = d.point_b;
  slot->normal = d.normal;
}

void ProximityQuery::update(const Poses& root_poses, std::vector<ProximityPair>& pairs) {
  std::size_t count = 0;
  const std::size_t n_obstacles = obstacles_.size();
  for (std::size_t r = 0; r < robot_.size(); ++r) {
    const RobotShape& rs = robot_[r];
    const Posed p = pose_shape(rs, base_ * root_poses[rs.link]);
    if (ground_ && ground_link_[rs.link] && p.box.min().z() < cutoff_) {
      const DistanceResult d = ground_distance(rs, p);
      if (d.distance < cutoff_) record(pairs, count, rs.link, ground_index(), d);
    }
    for (std::size_t o = 0; o < n_obstacles; ++o) {
      const int root = trees_[o].root;
      if (root < 0 || box_lower_bound(p.box, forest_.box(root)) >= cutoff_) continue;
      int& warm = warm_[r * n_obstacles + o];
      double best = cutoff_;
      int best_item = -1;
      DistanceResult best_result;
      auto consider = [&](int i) {
        const DistanceResult d = distance(rs, p, items_[i].shape);
        if (d.distance < best) {
          best = d.distance;
          best_item = i;
          best_result = d;
        }
      };
      // last tick's nearest bounds the search from the start
      if (warm >= 0) consider(warm);
      forest_.search(root, items_, p.box, best, warm, consider);
      warm = best_item;  // -1 when nothing is within the cutoff: no stale bound
      if (best_item >= 0) record(pairs, count, rs.link, static_cast<int>(o), best_result);
    }
  }
  finish(root_poses, pairs, count);
}

void ProximityQuery::update_brute_force(const Poses& root_poses,
                                        std::vector<ProximityPair>& pairs) const {
  std::size_t count = 0;
  int first = 0;
  std::vector<int> starts;
  for (const Obstacle& o : obstacles_) {
    starts.push_back(first);
    first += static_cast<int>(o.shapes.size());
  }
  for (const RobotShape& rs : robot_) {
    const Posed p = pose_shape(rs, base_ * root_poses[rs.link]);
    if (ground_ && ground_link_[rs.link]) {
      const DistanceResult d = ground_distance(rs, p);
      if (d.distance < cutoff_) record(pairs, count, rs.link, ground_index(), d);
    }
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
      // the tree reorders items inside an obstacle's range; the range is its own
      const int begin = starts[o], end = begin + static_cast<int>(obstacles_[o].shapes.size());
      DistanceResult best;
      best.distance = kInf;
      for (int i = begin; i < end; ++i) {
        const DistanceResult d = distance(rs, p, items_[i].shape);
        if (d.distance < best.distance) best = d;
      }
      if (best.distance < cutoff_) record(pairs, count, rs.link, static_cast<int>(o), best);
    }
  }
  finish(root_poses, pairs, count);
}

void ProximityQuery::finish(const Poses& root_poses, std::vector<ProximityPair>& pairs,
                            std::size_t count) const {
  pairs.resize(count);
  const int n = model_.dof();
  const std::vector<Link>& links = model_.links();
  world_.resize(root_poses.size());
  for (std::size_t i = 0; i < root_poses.size(); ++i) world_[i] = base_ * root_poses[i];
  for (ProximityPair& p : pairs) {
    // the Jacobian of the witness point as fixed on the link, straight in the
    // world frame (RobotModel::jacobian's columns without the angular rows)
    p.J_point.setZero(3, n);
    for (int i = p.link; i >= 0; i = links[i].parent) {
      const Link& l = links[i];
      if (l.joint < 0) continue;
      const Eigen::Vector3d z = world_[i].linear() * l.axis;
      p.J_point.col(l.joint) = l.prismatic ? z : z.cross(p.point_robot - world_[i].translation());
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const ProximityPair& a, const ProximityPair& b) { return a.distance < b.distance; });
}

}  // namespace vsnet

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
// [m] what the enclosing-capsule bound must clear the search's bound by before
// an exact distance is skipped: far above the bound's rounding (~1e-16 m)
constexpr double kBoundSlack = 1e-9;

}  // namespace

ProximityQuery::ProximityQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                               const std::vector<Obstacle>& obstacles, bool ground, double cutoff)
    : dof_(model.dof()), base_(base), ground_(ground), cutoff_(cutoff) {
  const std::vector<Link>& links = model.links();
  for (std::size_t l = 0; l < links.size(); ++l) {
    chain_.push_back({links[l].parent, links[l].joint, links[l].prismatic, links[l].axis});
    for (const Shape& s : links[l].collision)
      robot_.push_back({static_cast<int>(l), s,
                        s.type == Shape::Type::Capsule || s.type == Shape::Type::Sphere});
  }
  per_link_.resize(links.size());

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

  // one tree per obstacle over its shapes (an octomap has thousands of boxes),
  // and one over the obstacles' root boxes (a scene may have a hundred)
  for (const Obstacle& o : obstacles)
    for (const Shape& s : o.shapes) {
      Item& item = items_.emplace_back();
      item.shape = s;
      item.box = world_aabb(s);
      item.start_pose = s.pose;
      set_enclosing(item);
    }
  forest_.reserve(2 * items_.size() + 1);
  int first = 0;
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const int count = static_cast<int>(obstacles[o].shapes.size());
    Tree& tree = trees_.emplace_back();
    tree.first = first;
    tree.count = count;
    tree.movable = obstacles[o].movable;
    if (count > 0) {
      tree.root = forest_.build(items_, first, count);
      top_items_.push_back({forest_.box(tree.root), static_cast<int>(o)});
    }
    first += count;
  }
  if (!top_items_.empty()) {
    top_.reserve(2 * top_items_.size());
    top_root_ = top_.build(top_items_, 0, static_cast<int>(top_items_.size()));
    for (std::size_t k = 0; k < top_items_.size(); ++k) trees_[top_items_[k].obstacle].top_item = static_cast<int>(k);
  }
  warm_.assign(robot_.size() * obstacles.size(), -1);
}

void ProximityQuery::set_obstacle_pose(int obstacle, const Eigen::Isometry3d& displacement) {
  Tree& tree = trees_[obstacle];
  if (!tree.movable || tree.root < 0) return;
  tree.displacement = displacement;
  for (int i = tree.first; i < tree.first + tree.count; ++i) {
    items_[i].shape.pose = displacement * items_[i].start_pose;
    items_[i].box = world_aabb(items_[i].shape);
    set_enclosing(items_[i]);
  }
  top_items_[tree.top_item].box = forest_.refit(tree.root, items_);
  top_stale_ = true;
}

void ProximityQuery::set_obstacle_motion(int obstacle, const Eigen::Isometry3d& previous, double dt) {
  Tree& tree = trees_[obstacle];
  if (!tree.movable) return;
  tree.in_motion = dt > 0.0;
  if (!tree.in_motion) return;
  // a point p now was at back * p one frame ago: v(p) = (p - back * p) / dt
  const Eigen::Isometry3d back = previous * tree.displacement.inverse();
  tree.velocity_map = (Eigen::Matrix3d::Identity() - back.linear()) / dt;
  tree.velocity_offset = -back.translation() / dt;
}

void ProximityQuery::set_enclosing(Item& item) {
  // the solid cylinder lies inside the capsule of its radius around its axis
  const Shape& s = item.shape;
  item.bounded = s.type == Shape::Type::Cylinder;
  if (!item.bounded) return;
  const Eigen::Vector3d half = s.pose.linear().col(2) * (0.5 * s.length);
  item.enclosing = {s.pose.translation() - half, s.pose.translation() + half, s.radius};
}

bool ProximityQuery::cylinder_distance(const Posed& p, const Item& item, double bound, DistanceResult& result) {
  // the capsule around the cylinder's axis holds the cylinder: its distance
  // (closed) bounds the cylinder's from below once the capsules are apart
  // (> 0), so a shape skipped here is no nearer than `bound` and no result
  // changes; beside the cylinder it is the distance itself, else iterate
  bool exact = false;
  const double lower =
      capsule_cylinder_side(p.capsule, item.enclosing.a, item.enclosing.b, item.enclosing.radius, result, exact);
  if (lower > 0.0 && lower - kBoundSlack >= bound) return false;
  // what capsule_shape computes, without its second pass over the segments
  if (!exact) result = capsule_cylinder_iterative(p.capsule, item.shape.pose, item.shape.radius, 0.5 * item.shape.length);
  return true;
}

ProximityQuery::Posed ProximityQuery::pose_shape(const RobotShape& rs,
                                                 const Eigen::Isometry3d& link_world) const {
  Posed p;
  if (rs.capsule) {  // its world Shape is never read: the closed forms take the capsule
    p.capsule = to_capsule(rs.shape, link_world);
    p.box = capsule_aabb(p.capsule);
  } else {
    p.shape = rs.shape;
    p.shape.pose = link_world * rs.shape.pose;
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

void ProximityQuery::set_world_poses(const Poses& poses, bool world_frame) const {
  world_.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) world_[i] = world_frame ? poses[i] : base_ * poses[i];
}

void ProximityQuery::update(const Poses& root_poses, std::vector<ProximityPair>& pairs) {
  set_world_poses(root_poses, false);
  evaluate(&pairs);
}

void ProximityQuery::update_nearest(const Poses& poses, bool world_frame) {
  set_world_poses(poses, world_frame);
  evaluate(nullptr);
}

int ProximityQuery::nearest_item(std::size_t r, int o, const Posed& p, double bound, DistanceResult& result) {
  int& warm = warm_[r * trees_.size() + static_cast<std::size_t>(o)];
  double best = bound;
  int best_item = -1;
  const bool capsule = robot_[r].capsule;
  auto consider = [&](int i) {
    DistanceResult d;
    if (capsule && items_[i].bounded) {
      if (!cylinder_distance(p, items_[i], best, d)) return;
    } else {
      d = distance(robot_[r], p, items_[i].shape);
    }
    ++evaluations_;
    if (d.distance < best) {
      best = d.distance;
      best_item = i;
      result = d;
    }
  };
  // last evaluation's nearest bounds the search from the start
  if (warm >= 0) consider(warm);
  forest_.search(trees_[o].root, items_, p.box, best, warm, consider);
  warm = best_item;  // -1 when nothing is within the bound: no stale hint
  return best_item;
}

void ProximityQuery::track_movable() {
  per_obstacle_.assign(trees_.size(), ObstacleNearest{});
  tracked_.clear();
  for (std::size_t o = 0; o < trees_.size(); ++o) {
    Tree& tree = trees_[o];
    tree.tracked = tree.movable && tree.root >= 0;
    if (tree.tracked) tracked_.push_back(static_cast<int>(o));
  }
}

void ProximityQuery::visit_tracked(std::size_t r, const Posed& p, double cutoff,
                                   std::vector<ProximityPair>* pairs, std::size_t& count) {
  const int link = robot_[r].link;
  LinkNearest& nearest = per_link_[link];
  for (int o : tracked_) {
    ObstacleNearest& mine = per_obstacle_[o];
    // farther than all three it is no pair, not the link's nearest and not the obstacle's
    const double bound = std::max({cutoff, nearest.distance, mine.distance});
    DistanceResult d;
    if (nearest_item(r, o, p, bound, d) < 0) continue;
    if (d.distance < cutoff) record(*pairs, count, link, o, d);
    if (d.distance < nearest.distance) nearest = {d.distance, o, d.point_a, d.point_b};
    if (d.distance < mine.distance) mine = {d.distance, link, d.point_a, d.normal};
  }
}

void ProximityQuery::evaluate(std::vector<ProximityPair>* pairs) {
  if (top_stale_) {
    top_.refit(top_root_, top_items_);
    top_stale_ = false;
  }
  for (LinkNearest& n : per_link_) n.distance = kInf;
  for (int o : tracked_) per_obstacle_[o] = ObstacleNearest{};
  evaluations_ = 0;
  // without pairs nothing is wanted below a cutoff: the links' nearest alone bound the search
  const double cutoff = pairs != nullptr ? cutoff_ : -kInf;
  std::size_t count = 0;
  for (std::size_t r = 0; r < robot_.size(); ++r) {
    const RobotShape& rs = robot_[r];
    const Posed p = pose_shape(rs, world_[rs.link]);
    if (pairs != nullptr && ground_ && ground_link_[rs.link] && p.box.min().z() < cutoff_) {
      const DistanceResult d = ground_distance(rs, p);
      ++evaluations_;
      if (d.distance < cutoff_) record(*pairs, count, rs.link, ground_index(), d);
    }
    if (top_root_ < 0) continue;
    if (!tracked_.empty()) visit_tracked(r, p, cutoff, pairs, count);
    LinkNearest& nearest = per_link_[rs.link];
    // an obstacle farther than this can be neither a pair nor the link's nearest
    double bound = std::max(cutoff, nearest.distance);
    auto visit = [&](int k) {
      const int o = top_items_[k].obstacle;
      if (trees_[o].tracked) return;  // visit_tracked's
      DistanceResult d;
      if (nearest_item(r, o, p, bound, d) < 0) return;
      if (d.distance < cutoff) record(*pairs, count, rs.link, o, d);
      if (d.distance < nearest.distance) {
        nearest = {d.distance, o, d.point_a, d.point_b};
        bound = std::max(cutoff, d.distance);
      }
    };
    top_.search(top_root_, top_items_, p.box, bound, -1, visit);
  }
  if (pairs != nullptr) finish(*pairs, count);
}

void ProximityQuery::update_brute_force(const Poses& root_poses,
                                        std::vector<ProximityPair>& pairs) const {
  std::size_t count = 0;
  set_world_poses(root_poses, false);
  for (const RobotShape& rs : robot_) {
    const Posed p = pose_shape(rs, world_[rs.link]);
    if (ground_ && ground_link_[rs.link]) {
      const DistanceResult d = ground_distance(rs, p);
      if (d.distance < cutoff_) record(pairs, count, rs.link, ground_index(), d);
    }
    for (std::size_t o = 0; o < trees_.size(); ++o) {
      // the tree reorders items inside an obstacle's range; the range is its own
      const int begin = trees_[o].first, end = begin + trees_[o].count;
      DistanceResult best;
      best.distance = kInf;
      for (int i = begin; i < end; ++i) {
        const DistanceResult d = distance(rs, p, items_[i].shape);
        if (d.distance < best.distance) best = d;
      }
      if (best.distance < cutoff_) record(pairs, count, rs.link, static_cast<int>(o), best);
    }
  }
  finish(pairs, count);
}

void ProximityQuery::finish(std::vector<ProximityPair>& pairs, std::size_t count) const {
  pairs.resize(count);
  const int n = dof_;
  for (ProximityPair& p : pairs) {
    const Tree* tree = p.obstacle < static_cast<int>(trees_.size()) ? &trees_[p.obstacle] : nullptr;  // null: the ground
    p.obstacle_velocity = tree != nullptr && tree->in_motion
                              ? Eigen::Vector3d(tree->velocity_map * p.point_obstacle + tree->velocity_offset)
                              : Eigen::Vector3d::Zero();
    // the Jacobian of the witness point as fixed on the link, straight in the
    // world frame (RobotModel::jacobian's columns without the angular rows)
    p.J_point.setZero(3, n);
    for (int i = p.link; i >= 0; i = chain_[i].parent) {
      const ChainLink& l = chain_[i];
      if (l.joint < 0) continue;
      const Eigen::Vector3d z = world_[i].linear() * l.axis;
      p.J_point.col(l.joint) = l.prismatic ? z : z.cross(p.point_robot - world_[i].translation());
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const ProximityPair& a, const ProximityPair& b) { return a.distance < b.distance; });
}

}  // namespace vsnet

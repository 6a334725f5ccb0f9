#include "vsnet/sim/proximity.h"

#include <algorithm>
#include <limits>

#include "vsnet/geometry/gjk.h"

namespace vsnet {

ProximityQuery::ProximityQuery(const RobotModel& model, const Eigen::Isometry3d& base,
                               const std::vector<Obstacle>& obstacles, double cutoff)
    : model_(model), base_(base), obstacles_(obstacles), cutoff_(cutoff) {
  for (std::size_t l = 0; l < model.links().size(); ++l)
    for (const Shape& s : model.links()[l].collision) robot_.push_back({static_cast<int>(l), s});
  for (const Obstacle& o : obstacles) {
    ObstacleBounds b;
    for (const Shape& s : o.shapes) {
      b.shape_boxes.push_back(world_aabb(s));
      b.box.extend(b.shape_boxes.back());
    }
    bounds_.push_back(std::move(b));
  }
}

void ProximityQuery::update(const Poses& root_poses, std::vector<ProximityPair>& pairs) {
  std::size_t count = 0;
  const int n = model_.dof();
  for (const RobotShape& rs : robot_) {
    const Eigen::Isometry3d link_world = base_ * root_poses[rs.link];
    const bool capsule_like = rs.shape.type == Shape::Type::Capsule || rs.shape.type == Shape::Type::Sphere;
    const Capsule capsule = capsule_like ? to_capsule(rs.shape, link_world) : Capsule{};
    Shape world_shape = rs.shape;
    world_shape.pose = link_world * rs.shape.pose;
    Eigen::AlignedBox3d reach = capsule_like ? capsule_aabb(capsule) : world_aabb(world_shape);
    reach.min().array() -= cutoff_;
    reach.max().array() += cutoff_;
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
      if (!reach.intersects(bounds_[o].box)) continue;
      DistanceResult best;
      best.distance = std::numeric_limits<double>::infinity();
      const auto& shapes = obstacles_[o].shapes;
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        if (!reach.intersects(bounds_[o].shape_boxes[k])) continue;
        const DistanceResult d = capsule_like ? capsule_shape(capsule, shapes[k]) : gjk_distance(world_shape, shapes[k]);
        if (d.distance < best.distance) best = d;
      }
      if (!(best.distance < cutoff_)) continue;
      // one entry per (link, obstacle): a link with two shapes keeps its nearer
      ProximityPair* slot = nullptr;
      for (std::size_t i = 0; i < count; ++i)
        if (pairs[i].link == rs.link && pairs[i].obstacle == static_cast<int>(o)) slot = &pairs[i];
      if (slot && slot->distance <= best.distance) continue;
      if (!slot) {
        if (count == pairs.size()) pairs.emplace_back();
        slot = &pairs[count++];
      }
      slot->link = rs.link;
      slot->obstacle = static_cast<int>(o);
      slot->distance = best.distance;
      slot->point_robot = best.point_a;
      slot->point_obstacle = best.point_b;
      slot->normal = best.normal;
    }
  }
  pairs.resize(count);
  for (ProximityPair& p : pairs) {
    // the Jacobian of the witness point as fixed on the link, in the world
    const Eigen::Vector3d in_link = (base_ * root_poses[p.link]).inverse() * p.point_robot;
    model_.jacobian(root_poses, p.link, in_link, scratch_);
    p.J_point.resize(3, n);
    p.J_point.noalias() = base_.linear() * scratch_.topRows<3>();
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const ProximityPair& a, const ProximityPair& b) { return a.distance < b.distance; });
}

}  // namespace vsnet

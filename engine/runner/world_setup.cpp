#include "vsnet/runner/world_setup.h"

#include "vsnet/model/robot_model.h"

namespace vsnet {

std::vector<Obstacle> build_obstacles(const Scenario& scenario) {
  std::vector<Obstacle> obstacles;
  for (std::size_t i = 0; i < scenario.world.obstacles.size(); ++i) {
    const ObstacleConfig& config = scenario.world.obstacles[i];
    const Eigen::Isometry3d pose =
        make_pose(Eigen::Vector3d(config.pose.xyz[0], config.pose.xyz[1], config.pose.xyz[2]),
                  Eigen::Vector3d(config.pose.rpy[0], config.pose.rpy[1], config.pose.rpy[2]));
    Obstacle obstacle;
    obstacle.name = config.name;
    switch (config.kind) {
      case ObstacleConfig::Kind::Box:
        obstacle.shapes.push_back(Shape::box(Eigen::Vector3d(config.size[0], config.size[1], config.size[2]), pose));
        break;
      case ObstacleConfig::Kind::Cylinder:
        obstacle.shapes.push_back(Shape::cylinder(config.radius, config.length, pose));
        break;
      case ObstacleConfig::Kind::Sphere:
        obstacle.shapes.push_back(Shape::sphere(config.radius, pose));
        break;
      case ObstacleConfig::Kind::Capsule:
        obstacle.shapes.push_back(Shape::capsule(config.radius, config.length, pose));
        break;
      case ObstacleConfig::Kind::Octomap: {
        const std::string key = "world.obstacles[" + std::to_string(i) + "].octomap";
        try {
          obstacle.shapes = load_octomap_boxes(config.octomap);
        } catch (const std::exception& e) {
          throw error_at(scenario, scenario.mark(key), key, e.what());
        }
        // voxels are in the map's frame; the obstacle pose places the map
        for (auto& s : obstacle.shapes) s.pose = pose * s.pose;
        break;
      }
    }
    obstacle.movable = config.moves();
    obstacles.push_back(std::move(obstacle));
  }
  return obstacles;
}

std::vector<ObstacleMotion> build_motions(const Scenario& scenario) {
  std::vector<ObstacleMotion> motions;
  for (const ObstacleConfig& config : scenario.world.obstacles) {
    if (!config.moves()) {
      motions.emplace_back();
      continue;
    }
    std::vector<ObstacleMotion::Key> keys;
    for (const Keyframe& k : config.motion.keyframes) {
      const Eigen::Isometry3d pose = make_pose(Eigen::Vector3d(k.xyz[0], k.xyz[1], k.xyz[2]),
                                               Eigen::Vector3d(k.rpy[0], k.rpy[1], k.rpy[2]));
      keys.push_back({k.t, pose.translation(), Eigen::Quaterniond(pose.linear())});
    }
    const Pose& p = config.pose;
    motions.emplace_back(make_pose(Eigen::Vector3d(p.xyz[0], p.xyz[1], p.xyz[2]),
                                   Eigen::Vector3d(p.rpy[0], p.rpy[1], p.rpy[2])),
                         std::move(keys));
  }
  return motions;
}

bool has_moving_obstacles(const Scenario& scenario) {
  for (const ObstacleConfig& config : scenario.world.obstacles)
    if (config.moves()) return true;
  return false;
}

}  // namespace vsnet

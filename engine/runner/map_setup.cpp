#include "vsnet/runner/map_setup.h"

#include "vsnet/model/robot_model.h"

namespace vsnet {

namespace {

Eigen::Vector3d to_vector(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

OccupancySpec occupancy_spec(const Scenario& scenario) {
  OccupancySpec spec;
  spec.bounds = Eigen::AlignedBox3d(to_vector(scenario.map.bounds.min), to_vector(scenario.map.bounds.max));
  spec.voxel_size = scenario.map.voxel_size;
  spec.ground = scenario.world.ground;
  if (scenario.map.robot_base_as_obstacle)
    spec.robot_base = make_pose(to_vector(scenario.robot.base.xyz), to_vector(scenario.robot.base.rpy));
  return spec;
}

VoxelGrid build_occupancy_grid(const Scenario& scenario, const std::vector<Obstacle>& obstacles) {
  return build_occupancy(occupancy_spec(scenario), obstacles);
}

DistanceField build_distance_field(const Scenario& scenario, const std::vector<Obstacle>& obstacles) {
  return DistanceField(build_occupancy_grid(scenario, obstacles));
}

std::unique_ptr<MovingObstacleMap> build_moving_map(const Scenario& scenario, const std::vector<Obstacle>& obstacles,
                                                    const std::vector<int>& moving) {
  return std::make_unique<MovingObstacleMap>(occupancy_spec(scenario), obstacles, moving);
}

void write_octomap(const Scenario& scenario, const std::vector<Obstacle>& obstacles,
                   const std::string& out_bt) {
  // The base column is the planner's model of the robot's own base, not an
  // obstacle: written out, the map would hold panda_link0 inside itself and
  // collide with it at the first tick when loaded back as an `octomap:`
  // obstacle. The scenario that loads the map adds the column again
  // (map.robot_base_as_obstacle), so its planner sees the same grid. Only
  // the column is left out: every obstacle's voxels are written, also those
  // inside the column.
  OccupancySpec spec = occupancy_spec(scenario);
  spec.robot_base.reset();
  write_octree(build_occupancy(spec, obstacles), out_bt);
}

}  // namespace vsnet

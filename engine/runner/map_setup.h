#pragma once
// The scenario's map block as the planner's occupancy grid and distance field
// (thesis 4.1, chapter 5): obstacles, the robot's base column, the ground.

#include <memory>
#include <string>
#include <vector>

#include "vsnet/scenario/scenario.h"
#include "vsnet/world/distance_field.h"
#include "vsnet/world/moving_map.h"
#include "vsnet/world/obstacle.h"
#include "vsnet/world/occupancy.h"

namespace vsnet {

/// map.bounds, map.voxel_size, world.ground, and the robot base pose when
/// map.robot_base_as_obstacle.
OccupancySpec occupancy_spec(const Scenario& scenario);

/// The occupancy grid of the scenario (`obstacles` from build_obstacles()).
VoxelGrid build_occupancy_grid(const Scenario& scenario, const std::vector<Obstacle>& obstacles);

/// The occupancy grid and its exact squared EDT, computed on one thread (the
/// runner's timing.edt_ms measures this call).
DistanceField build_distance_field(const Scenario& scenario, const std::vector<Obstacle>& obstacles);

/// The same map and field for a world whose obstacles `moving` (indices
/// into `obstacles`) move: updated incrementally as they are moved, equal
/// after each refresh to build_distance_field() of the obstacles as placed.
std::unique_ptr<MovingObstacleMap> build_moving_map(const Scenario& scenario, const std::vector<Obstacle>& obstacles,
                                                    const std::vector<int>& moving);

/// `vsnet map`: the occupancy grid as a binary OctoMap at `out_bt`, without
/// the robot's base column (the planner adds it again when the map is loaded
/// as an `octomap:` obstacle; written out, it would collide with the robot's
/// first link). Throws std::runtime_error naming the file when it cannot be
/// written.
void write_octomap(const Scenario& scenario, const std::vector<Obstacle>& obstacles,
                   const std::string& out_bt);

}  // namespace vsnet

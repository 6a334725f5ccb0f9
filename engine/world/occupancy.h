#pragma once
// The world as an occupancy grid (thesis 2.1, 4.1, chapter 5): obstacles
// rasterised conservatively into a VoxelGrid, the robot's base column and the
// ground; and the grid as an OctoMap OcTree for `vsnet map`.
//
// Conservative means a voxel is occupied when its closed cube intersects an
// obstacle's interior (touching a face does not count, so OctoMap leaves on
// the grid's lattice map one to one). Then for any point p, the true distance
// to the obstacles is at least the distance field's value minus half a voxel
// diagonal (sqrt(3)/2 voxel_size): the field measures to occupied voxel
// centres, and each obstacle point lies in an occupied voxel.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vsnet/geometry/shapes.h"
#include "vsnet/world/distance_field.h"
#include "vsnet/world/obstacle.h"

namespace octomap {
class OcTree;
}

namespace vsnet {

/// The robot's base column (panda_link0 and the foot of link1) as the thesis
/// maps it (chapter 5, Figure 5.2): a solid cylinder standing on the base.
inline constexpr double kBaseColumnRadius = 0.09;  // [m]
inline constexpr double kBaseColumnHeight = 0.14;  // [m] above the base frame

/// What goes into the map. Plain data so that engine/world does not depend on
/// the scenario module (engine/runner/map_setup.h fills it from a Scenario).
struct OccupancySpec {
  Eigen::AlignedBox3d bounds;  // [m] world frame, the grid covers it
  double voxel_size = 0.02;    // [m]
  /// The ground is the half space z < 0. Every voxel reaching below z = 0 is
  /// occupied, and so is the half space below the grid (VoxelGrid::
  /// floor_occupied): with the usual bounds.min.z = 0 the ground is then a
  /// virtual layer just under the grid, and no workspace voxel is lost to it.
  /// With bounds.min.z > 0 this raises the ground to the map's floor
  /// (conservative: nothing below the map is known to be free).
  bool ground = true;
  /// The robot base pose when its column is mapped, else empty.
  std::optional<Eigen::Isometry3d> robot_base;
};

/// The base column shape at `base` (world frame).
Shape robot_base_column(const Eigen::Isometry3d& base);

/// Marks every voxel of `grid` whose cube intersects `shape` (world frame,
/// any Shape type). Returns how many voxels it newly marked.
std::int64_t rasterise(const Shape& shape, VoxelGrid& grid);

/// The voxels of `grid` (VoxelGrid::index, in grid order) that rasterise()
/// marks for `shape` in a free grid: the same range and the same test.
std::vector<std::int64_t> shape_voxels(const Shape& shape, const VoxelGrid& grid);

/// Whether the axis-aligned cube `voxel` intersects the interior of `shape`
/// by more than a hair (1e-9 m): the test rasterise() applies to each voxel.
bool voxel_intersects(const Eigen::AlignedBox3d& voxel, const Shape& shape);

/// The whole map: obstacles (every shape, OctoMap leaves included), the base
/// column, the ground. Throws std::invalid_argument for a bad spec.
VoxelGrid build_occupancy(const OccupancySpec& spec, const std::vector<Obstacle>& obstacles);

/// The grid as an OcTree of the same resolution: one occupied leaf at each
/// occupied voxel centre (free space is left unknown, as OctoMap viewers
/// show only occupied leaves anyway), pruned. The octree's
/// lattice is anchored at 0, so leaves coincide with voxels exactly when
/// grid.origin() is a multiple of voxel_size (the default bounds are).
/// The floor layer (floor_occupied) is not exported: it is outside the map.
std::unique_ptr<octomap::OcTree> to_octree(const VoxelGrid& grid);

/// Writes to_octree(grid) as a binary OctoMap (.bt). Throws
/// std::runtime_error naming the file when it cannot be written.
void write_octree(const VoxelGrid& grid, const std::string& bt_path);

}  // namespace vsnet

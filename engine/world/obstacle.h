#pragma once
// The obstacles of the world, as primitive shapes in the world frame.

#include <string>
#include <vector>

#include "vsnet/geometry/shapes.h"

namespace vsnet {

/// One named obstacle: a primitive, or every occupied voxel of an OctoMap.
/// The ground is not an Obstacle; it is an option of the simulated world.
struct Obstacle {
  std::string name;
  std::vector<Shape> shapes;  // world frame; an octomap obstacle has one Box per occupied leaf
  /// Moves during the run (a scenario `motion`): `shapes` are then its pose
  /// at t = 0, and the monitors keep it out of their static search trees.
  bool movable = false;
};

/// Every occupied leaf of an OctoMap `.bt` file as an axis-aligned box of the
/// leaf's size (coarser pruned leaves give larger boxes), world frame.
/// Throws std::runtime_error naming the file when it is missing or corrupt.
std::vector<Shape> load_octomap_boxes(const std::string& bt_path);

}  // namespace vsnet

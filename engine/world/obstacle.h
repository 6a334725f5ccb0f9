#pragma once
// The obstacles of the world, as primitive shapes in the world frame.

#include <cstdint>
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

/// Bounds on an OctoMap file (each refusal names the file and the bound).
inline constexpr std::uintmax_t kMaxOctomapBytes = 64u << 20;  // [bytes]
inline constexpr std::uint64_t kMaxOctomapNodes = 4'000'000;    // tree nodes, inner and leaf
inline constexpr std::uint64_t kMaxOctomapOccupied = 500'000;   // occupied leaves (one box each)
inline constexpr double kMinOctomapResolution = 1e-4;           // [m]
inline constexpr double kMaxOctomapResolution = 10.0;           // [m]
/// OctoMap's keys are 16 bits: leaves are at most 16 levels below the root.
inline constexpr int kOctomapTreeDepth = 16;

/// What the structural check of a binary OctoMap found.
struct OctomapSummary {
  double resolution = 0.0;         // [m] finest leaf edge
  std::uint64_t nodes = 0;         // every node, as the header's `size` counts them
  std::uint64_t occupied_leaves = 0;
};

/// Checks the bytes of a binary OctoMap (`.bt`) without OctoMap, whose
/// reader trusts them (it recurses once per level, reads past the end of a
/// truncated file, and takes `size 0` for an empty tree): the header
/// (`id OcTree`, `size`, `res`, `data`), then the tree walked iteratively —
/// no node deeper than 16 levels, the node count equal to `size`, the data
/// ending exactly at the end of the file, at least one occupied leaf, and
/// the bounds above. Throws std::runtime_error "PATH: ..." otherwise.
OctomapSummary check_octomap_bytes(const std::string& bytes, const std::string& path);

/// Every occupied leaf of an OctoMap `.bt` file as an axis-aligned box of the
/// leaf's size (coarser pruned leaves give larger boxes), world frame. The
/// file is read once and checked by check_octomap_bytes() before OctoMap sees
/// it. Throws std::runtime_error naming the file when it is missing, too
/// large or corrupt.
std::vector<Shape> load_octomap_boxes(const std::string& bt_path);

}  // namespace vsnet

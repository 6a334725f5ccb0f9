#pragma once
// The occupancy voxel grid of the world and its exact squared Euclidean
// distance transform (thesis 2.2, 4.1): an engine service, read-only to every
// plugin (plugins get `const DistanceField*`, which may be null).
// The occupancy and the squared distances live in huge pages (large_buffer.h);
// the squared distances stay uninitialised until the transform writes them.

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vsnet/world/large_buffer.h"

namespace vsnet {

/// A dense boolean occupancy grid over an axis-aligned box. Voxel (i, j, k)
/// covers origin + voxel_size * [i, i+1) x [j, j+1) x [k, k+1); its centre is
/// origin + voxel_size * (i + 0.5, j + 0.5, k + 0.5). Storage is x fastest.
class VoxelGrid {
 public:
  /// One byte a voxel, nonzero when occupied (in 2 MB pages from 256 kB on:
  /// a fresh grid costs one page fault, not one per 4 kB).
  using Occupancy = std::vector<std::uint8_t, LargeBufferAllocator<std::uint8_t>>;
  VoxelGrid() = default;
  /// dims = ceil((max - min) / voxel_size) per axis; all free.
  VoxelGrid(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double voxel_size);

  const Eigen::Vector3d& origin() const { return origin_; }  // [m] min corner
  double voxel_size() const { return voxel_size_; }          // [m]
  const Eigen::Vector3i& dims() const { return dims_; }
  /// Voxel count, in 64 bits (dims_.prod() is an int and overflows past 2^31).
  std::int64_t size() const {
    return static_cast<std::int64_t>(dims_.x()) * dims_.y() * dims_.z();
  }
  std::int64_t index(int i, int j, int k) const {
    return i + static_cast<std::int64_t>(dims_.x()) * (j + static_cast<std::int64_t>(dims_.y()) * k);
  }
  bool inside(const Eigen::Vector3i& v) const {
    return (v.array() >= 0).all() && (v.array() < dims_.array()).all();
  }
  /// The voxel containing p (may be outside the grid: check inside()).
  Eigen::Vector3i voxel_of(const Eigen::Vector3d& p) const;
  Eigen::Vector3d centre(const Eigen::Vector3i& v) const;
  bool occupied(int i, int j, int k) const { return occupancy_[index(i, j, k)] != 0; }
  void set_occupied(int i, int j, int k, bool value = true) { occupancy_[index(i, j, k)] = value; }
  const Occupancy& data() const { return occupancy_; }
  Occupancy& data() { return occupancy_; }
  /// The half space below the grid (z < origin.z) counts as occupied: the
  /// ground under a map whose floor is at or above z = 0. The distance
  /// transform then sees a virtual occupied layer of voxels at k = -1.
  bool floor_occupied() const { return floor_occupied_; }
  void set_floor_occupied(bool value) { floor_occupied_ = value; }
  std::int64_t count_occupied() const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double voxel_size_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  Occupancy occupancy_;
  bool floor_occupied_ = false;
};

class DistanceField {
 public:
  DistanceField() = default;
  /// squared_voxels() of every voxel when nothing is occupied.
  static constexpr std::int32_t kFar = std::numeric_limits<std::int32_t>::max();
  /// Squared distances of every voxel, in grid order (x fastest).
  using SquaredData = std::vector<std::int32_t, LargeBufferAllocator<std::int32_t>>;

  /// The exact squared EDT of `grid` (separable, Saito-Toriwaki / Meijster).
  /// Throws std::invalid_argument when a squared distance across the grid
  /// would not fit in 31 bits (an axis of more than ~26 000 voxels).
  explicit DistanceField(VoxelGrid grid);
  /// The same, computed on `threads` threads (>= 1; the result is identical).
  DistanceField(VoxelGrid grid, int threads);

  /// Whether a grid of `dims` voxels can be transformed: every squared
  /// distance across it (the floor layer included) must fit in 30 bits, so
  /// an axis of more than about 26 000 voxels cannot.
  static bool supports(const Eigen::Vector3i& dims);

  const VoxelGrid& grid() const { return grid_; }
  /// Squared distance from voxel centre (i, j, k) to the nearest occupied
  /// voxel centre, in voxel units squared (0 in an occupied voxel; a large
  /// sentinel when the grid has no occupied voxel).
  std::int32_t squared_voxels(int i, int j, int k) const { return sq_[grid_.index(i, j, k)]; }
  /// [m] voxel_size * sqrt(squared_voxels) at a voxel centre (v inside the
  /// grid). With nothing occupied: voxel_size * sqrt(kFar), large and finite.
  double distance_at(const Eigen::Vector3i& v) const;
  /// [m] trilinear interpolation of the voxel-centre distances; points outside
  /// the grid are clamped to it.
  double distance(const Eigen::Vector3d& p) const;
  /// [1] gradient of distance(p) (of the trilinear interpolant).
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;
  bool empty() const { return sq_.empty(); }
  const SquaredData& squared_data() const { return sq_; }

 private:
  // rewrites the occupancy and the squared distances in place, keeping them
  // equal to a full transform (incremental_field.h)
  friend class IncrementalDistanceField;
  VoxelGrid grid_;
  SquaredData sq_;
};

}  // namespace vsnet

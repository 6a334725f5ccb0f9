#pragma once
// The occupancy map and distance field of a world whose obstacles move: when
// a moving obstacle is seen somewhere else, only the voxels it left or
// entered change, and the field follows incrementally (incremental_field.h),
// equal after each refresh() to the full map and transform of the world
// with every obstacle where it was last moved to (build_occupancy, then
// DistanceField).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "vsnet/world/incremental_field.h"
#include "vsnet/world/obstacle.h"
#include "vsnet/world/occupancy.h"

namespace vsnet {

class MovingObstacleMap {
 public:
  /// `obstacles` as loaded (their shapes at t = 0); `moving`: the indices of
  /// those that may move. Builds the map and its field in full.
  MovingObstacleMap(const OccupancySpec& spec, std::vector<Obstacle> obstacles, std::vector<int> moving);

  const DistanceField& field() const { return field_->field(); }
  const VoxelGrid& grid() const { return field_->grid(); }

  /// Places obstacle `index` (one of `moving`) at `pose`: world <- its
  /// t = 0 pose (ObstaclePose::pose). The field follows at refresh().
  void move(int index, const Eigen::Isometry3d& pose);
  /// The field up to date with every move() since the last refresh.
  IncrementalDistanceField::Work refresh() { return field_->refresh(); }

 private:
  // the voxels of `grid` obstacle `index` covers at `pose`, each once
  std::vector<std::int64_t> voxels_at(const VoxelGrid& grid, int index, const Eigen::Isometry3d& pose) const;

  std::vector<Obstacle> obstacles_;  // at t = 0
  std::vector<int> moving_;
  VoxelGrid::Occupancy fixed_;               // occupancy of everything that does not move
  std::vector<std::uint16_t> covered_by_;    // per voxel: how many moving obstacles cover it
  std::vector<std::vector<std::int64_t>> voxels_;  // per obstacle: the voxels it covers now (moving ones)
  std::unique_ptr<IncrementalDistanceField> field_;
};

}  // namespace vsnet

#include "vsnet/world/moving_map.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vsnet {

MovingObstacleMap::MovingObstacleMap(const OccupancySpec& spec, std::vector<Obstacle> obstacles,
                                     std::vector<int> moving)
    : obstacles_(std::move(obstacles)), moving_(std::move(moving)) {
  std::vector<Obstacle> fixed;
  std::vector<bool> moves(obstacles_.size(), false);
  for (int index : moving_) {
    if (index < 0 || static_cast<std::size_t>(index) >= obstacles_.size())
      throw std::invalid_argument("MovingObstacleMap: no obstacle " + std::to_string(index));
    moves[static_cast<std::size_t>(index)] = true;
  }
  for (std::size_t i = 0; i < obstacles_.size(); ++i)
    if (!moves[i]) fixed.push_back(obstacles_[i]);
  // what does not move, then the whole map: build_occupancy of every
  // obstacle is the union of the two (each voxel is marked by the same test)
  VoxelGrid grid = build_occupancy(spec, fixed);
  fixed_ = grid.data();
  covered_by_.assign(fixed_.size(), 0);
  voxels_.resize(obstacles_.size());
  for (int index : moving_) {
    voxels_[static_cast<std::size_t>(index)] = voxels_at(grid, index, Eigen::Isometry3d::Identity());
    for (std::int64_t v : voxels_[static_cast<std::size_t>(index)]) {
      ++covered_by_[static_cast<std::size_t>(v)];
      grid.data()[static_cast<std::size_t>(v)] = 1;
    }
  }
  field_ = std::make_unique<IncrementalDistanceField>(std::move(grid));
}

std::vector<std::int64_t> MovingObstacleMap::voxels_at(const VoxelGrid& grid, int index,
                                                       const Eigen::Isometry3d& pose) const {
  std::vector<std::int64_t> out;
  for (Shape shape : obstacles_[static_cast<std::size_t>(index)].shapes) {
    shape.pose = pose * shape.pose;
    const std::vector<std::int64_t> some = shape_voxels(shape, grid);
    out.insert(out.end(), some.begin(), some.end());
  }
  // an obstacle of several shapes covers a voxel once
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void MovingObstacleMap::move(int index, const Eigen::Isometry3d& pose) {
  if (std::find(moving_.begin(), moving_.end(), index) == moving_.end())
    throw std::invalid_argument("MovingObstacleMap: obstacle " + std::to_string(index) + " does not move");
  std::vector<std::int64_t>& now = voxels_[static_cast<std::size_t>(index)];
  const std::vector<std::int64_t> old = std::move(now);
  now = voxels_at(grid(), index, pose);
  for (std::int64_t v : old) --covered_by_[static_cast<std::size_t>(v)];
  for (std::int64_t v : now) ++covered_by_[static_cast<std::size_t>(v)];
  // only the voxels it left or entered can change (set_occupied ignores the rest)
  auto settle = [&](std::int64_t v) {
    const auto at = static_cast<std::size_t>(v);
    field_->set_occupied(v, fixed_[at] != 0 || covered_by_[at] > 0);
  };
  for (std::int64_t v : old) settle(v);
  for (std::int64_t v : now) settle(v);
}

}  // namespace vsnet

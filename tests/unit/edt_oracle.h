#pragma once
// The brute-force oracle of the squared EDT (test_edt, test_edt_incremental).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "vsnet/world/distance_field.h"

namespace vsnet {

// min over occupied voxels of the squared centre distance (the floor layer,
// when occupied, is every voxel at k = -1); kFar when none.
inline DistanceField::SquaredData brute_force(const VoxelGrid& g) {
  const Eigen::Vector3i d = g.dims();
  std::vector<Eigen::Vector3i> occ;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        if (g.occupied(i, j, k)) occ.emplace_back(i, j, k);
  DistanceField::SquaredData out(g.size(), DistanceField::kFar);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        std::int64_t best = DistanceField::kFar;
        for (const auto& o : occ) {
          const std::int64_t dx = i - o.x(), dy = j - o.y(), dz = k - o.z();
          best = std::min(best, dx * dx + dy * dy + dz * dz);
        }
        if (g.floor_occupied()) best = std::min<std::int64_t>(best, std::int64_t(k + 1) * (k + 1));
        out[g.index(i, j, k)] = static_cast<std::int32_t>(best);
      }
  return out;
}

}  // namespace vsnet

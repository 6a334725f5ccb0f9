#pragma once
// A distance field kept up to date as voxels change, without a full
// transform: after refresh() it holds exactly what DistanceField(grid())
// would (every squared distance equal), so nothing that reads it can tell.
//
// Why it is exact: the transform is separable (distance_field.cpp). Its
// first two passes give each z-slab's own 2-D transform, which depends on
// that slab's occupancy only; the last pass takes, for each z-column, the
// lower envelope of the parabolas (k - k')^2 + g(k'), g the column's 2-D
// values. Voxels that change in slab k change only slab k's 2-D transform,
// which is recomputed whole (a slab is 1/nz of the grid), and a z-column
// needs its envelope again only where one of its changed parabolas, old
// or new, can reach the envelope. That is tested conservatively (a column
// that need not be recomputed may be; none that must is skipped):
//   g_min + dist(k, [k_lo, k_hi])^2 <= F_old(k) for some k,
// g_min the lowest old or new value among the column's changed parabolas,
// [k_lo, k_hi] the slabs they are in, F_old the field before the change.
// When it fails everywhere, no changed parabola, old or new, is on or
// below the envelope anywhere, and the envelope is the unchanged
// parabolas' alone, before and after. A recomputed column goes through
// the same line scan as the full transform.
//
// This is the separable counterpart of FIESTA's and Voxblox's incremental
// ESDFs (raise and lower wavefronts from the changed voxels): those
// propagate nearest-obstacle links voxel to voxel, which is fast but can
// miss the true nearest obstacle by a little; here each recomputed line is
// the exact 1-D transform, and the region is bounded by the test above.
// For one hand-sized obstacle moving 5 cm on a 2 cm table-top map the
// recomputed columns are those whose nearest obstacle can be the hand
// (above and around it, bounded by the ground and the other obstacles).

#include <cstdint>
#include <memory>
#include <vector>

#include "vsnet/world/distance_field.h"

namespace vsnet {

namespace edt {
class Passes;
}

class IncrementalDistanceField {
 public:
  /// The full transform of `grid` (equal to DistanceField(grid)) and every
  /// slab's 2-D transform, kept for the updates.
  explicit IncrementalDistanceField(VoxelGrid grid);
  ~IncrementalDistanceField();
  // the passes refer to the field's grid: neither copied nor moved
  IncrementalDistanceField(const IncrementalDistanceField&) = delete;
  IncrementalDistanceField& operator=(const IncrementalDistanceField&) = delete;

  /// Up to date after refresh(); stable in memory (its address never changes).
  const DistanceField& field() const { return field_; }
  const VoxelGrid& grid() const { return field_.grid(); }

  /// Sets the occupancy of voxel `index` (VoxelGrid::index); the field
  /// follows at the next refresh().
  void set_occupied(std::int64_t index, bool occupied);

  /// What a refresh recomputed.
  struct Work {
    int slabs = 0;               // z-slabs whose occupancy changed (2-D transforms redone)
    std::int64_t columns = 0;    // z-columns whose 2-D values changed
    std::int64_t recomputed = 0; // z-columns whose envelope was computed again
  };
  /// Brings the field up to date with every set_occupied() since the last one.
  Work refresh();

 private:
  // records the columns whose 2-D values differ in slab k's new transform
  // (slab_scratch_), and keeps the new ones
  void note_changes(int k);
  // the changed columns to compute again (the test in the header comment)
  void find_columns_to_recompute();
  void recompute_columns();

  DistanceField field_;
  DistanceField::SquaredData slabs_;  // every slab's 2-D transform (the z pass's input)
  std::unique_ptr<edt::Passes> passes_;
  std::vector<std::uint8_t> dirty_slab_;  // per k: its occupancy changed
  bool dirty_ = false;
  // per z-column (j * nx + i), for the changes of one refresh
  std::vector<std::int32_t> low_;          // g_min; kUnchanged when no parabola changed
  std::vector<std::int32_t> k_lo_, k_hi_;  // the slabs of its changed parabolas
  std::vector<std::uint8_t> recompute_;
  std::int64_t first_changed_ = 0, last_changed_ = -1;  // column range holding every change
  std::vector<std::int32_t> slab_scratch_;
};

}  // namespace vsnet

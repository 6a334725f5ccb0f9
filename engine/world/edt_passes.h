#pragma once
// The separable EDT's passes on parts of a grid (for IncrementalDistanceField,
// incremental_field.h): the same line scans as DistanceField's constructor
// (distance_field.cpp), so a part recomputed here equals the same part of a
// full transform. Internal to engine/world.

#include <cstdint>
#include <memory>

#include "vsnet/world/distance_field.h"

namespace vsnet::edt {

class Passes {
 public:
  /// For transforms of `grid` (kept by reference: it must outlive this).
  explicit Passes(const VoxelGrid& grid);
  ~Passes();
  Passes(const Passes&) = delete;
  Passes& operator=(const Passes&) = delete;

  /// The squared 2-D EDT of slab k (z = k): the x pass of its ny rows, then
  /// the envelope along y, into `slab` (nx * ny values, x fastest). A column
  /// of the slab without an occupied voxel holds "none" (at least 2^30):
  /// what the full transform holds there before its z pass.
  void slab(int k, std::int32_t* slab) const;

  /// The final pass along z, in place, of the `width` columns x0 .. x0 +
  /// width - 1 of row j of `field` (the whole grid's nx * ny * nz values,
  /// holding the slab transforms in those columns): the squared 3-D EDT
  /// there afterwards, with the floor and DistanceField::kFar as the full
  /// transform has them.
  void columns(std::int32_t* field, int j, int x0, int width) const;

 private:
  struct Scratch;
  const VoxelGrid& grid_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace vsnet::edt

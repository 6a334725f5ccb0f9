#include "vsnet/world/incremental_field.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "vsnet/world/edt_passes.h"

namespace vsnet {

namespace {

// low_ of a column none of whose parabolas changed (its k_lo_, k_hi_ are -1)
constexpr std::int32_t kUnchanged = std::numeric_limits<std::int32_t>::max();

}  // namespace

IncrementalDistanceField::IncrementalDistanceField(VoxelGrid grid) : field_(std::move(grid)) {
  const VoxelGrid& g = field_.grid_;
  if (g.size() == 0) return;
  passes_ = std::make_unique<edt::Passes>(g);
  const std::ptrdiff_t plane = std::ptrdiff_t(g.dims().x()) * g.dims().y();
  slabs_.resize(static_cast<std::size_t>(g.size()));
  for (int k = 0; k < g.dims().z(); ++k) passes_->slab(k, slabs_.data() + k * plane);
  dirty_slab_.assign(static_cast<std::size_t>(g.dims().z()), 0);
  low_.assign(static_cast<std::size_t>(plane), kUnchanged);
  k_lo_.assign(static_cast<std::size_t>(plane), -1);
  k_hi_.assign(static_cast<std::size_t>(plane), -1);
  recompute_.assign(static_cast<std::size_t>(plane), 0);
  slab_scratch_.resize(static_cast<std::size_t>(plane));
}

IncrementalDistanceField::~IncrementalDistanceField() = default;

void IncrementalDistanceField::set_occupied(std::int64_t index, bool occupied) {
  std::uint8_t& cell = field_.grid_.data()[static_cast<std::size_t>(index)];
  if ((cell != 0) == occupied) return;
  cell = occupied;
  const std::int64_t plane = std::int64_t(grid().dims().x()) * grid().dims().y();
  dirty_slab_[static_cast<std::size_t>(index / plane)] = 1;
  dirty_ = true;
}

IncrementalDistanceField::Work IncrementalDistanceField::refresh() {
  Work work;
  if (!dirty_) return work;
  const VoxelGrid& g = grid();
  const std::int64_t plane = std::int64_t(g.dims().x()) * g.dims().y();
  first_changed_ = plane;
  last_changed_ = -1;
  // each changed slab's 2-D transform again; the columns whose values changed
  for (int k = 0; k < g.dims().z(); ++k) {
    if (!dirty_slab_[static_cast<std::size_t>(k)]) continue;
    dirty_slab_[static_cast<std::size_t>(k)] = 0;
    ++work.slabs;
    passes_->slab(k, slab_scratch_.data());
    note_changes(k);
  }
  dirty_ = false;
  if (last_changed_ < first_changed_) return work;
  find_columns_to_recompute();
  for (std::int64_t c = first_changed_; c <= last_changed_; ++c) {
    work.columns += low_[static_cast<std::size_t>(c)] != kUnchanged;
    work.recomputed += recompute_[static_cast<std::size_t>(c)];
  }
  recompute_columns();
  return work;
}

void IncrementalDistanceField::note_changes(int k) {
  const std::int64_t plane = static_cast<std::int64_t>(slab_scratch_.size());
  const std::int32_t* now = slab_scratch_.data();
  std::int32_t* old = slabs_.data() + k * plane;
  std::int32_t* low = low_.data();
  std::int32_t* k_lo = k_lo_.data();
  std::int32_t* k_hi = k_hi_.data();
  std::int64_t first = first_changed_, last = last_changed_;
  // without branches, so that it vectorises: most columns of a slab that
  // holds a moved obstacle change
  for (std::int64_t c = 0; c < plane; ++c) {
    const bool changed = now[c] != old[c];
    low[c] = changed ? std::min(low[c], std::min(now[c], old[c])) : low[c];
    k_lo[c] = changed && k_lo[c] < 0 ? k : k_lo[c];
    k_hi[c] = changed ? k : k_hi[c];
    old[c] = now[c];
    first = changed ? std::min(first, c) : first;
    last = changed ? std::max(last, c) : last;
  }
  first_changed_ = first;
  last_changed_ = last;
}

void IncrementalDistanceField::find_columns_to_recompute() {
  const VoxelGrid& g = grid();
  const int nz = g.dims().z();
  const std::int64_t first = first_changed_, count = last_changed_ - first_changed_ + 1;
  const std::int32_t* low = low_.data() + first;
  const std::int32_t* k_hi = k_hi_.data() + first;
  std::uint8_t* recompute = recompute_.data() + first;
  if (g.floor_occupied()) {
    // the floor bounds the field: F_old(k) <= (k + 1)^2, so a changed
    // parabola can reach the envelope only where low + off(k)^2 <= (k + 1)^2
    // for some k, and (k + 1)^2 - off(k)^2 is largest at the top, k = nz - 1:
    // (k_hi + 1) (2 nz - 1 - k_hi). In 64 bits (low may be INT32_MAX).
    for (std::int64_t c = 0; c < count; ++c) {
      const std::int64_t top = std::int64_t(k_hi[c] + 1) * (2 * nz - 1 - k_hi[c]);
      recompute[c] = static_cast<std::uint8_t>(low[c] != kUnchanged && low[c] <= top);
    }
    return;
  }
  // no floor: against the field itself, plane by plane
  const std::int64_t plane = std::int64_t(g.dims().x()) * g.dims().y();
  const std::int32_t* k_lo = k_lo_.data() + first;
  for (int k = 0; k < nz; ++k) {
    const std::int32_t* layer = field_.sq_.data() + k * plane + first;
    // in 32 bits without overflow: the field is >= 0 and low <= 2^30
    // ("none"), so field - low fits; off <= nz, whose square fits
    // (check_dims). An unchanged column has low = INT32_MAX and k_lo =
    // k_hi = -1: off >= 1 > field - low, never recomputed.
    for (std::int64_t c = 0; c < count; ++c) {
      const std::int32_t off = std::max(std::max(k_lo[c] - k, k - k_hi[c]), 0);
      recompute[c] |= static_cast<std::uint8_t>(off * off <= layer[c] - low[c]);
    }
  }
}

void IncrementalDistanceField::recompute_columns() {
  const VoxelGrid& g = grid();
  const int nx = g.dims().x(), nz = g.dims().z();
  const std::int64_t plane = std::int64_t(nx) * g.dims().y();
  std::int32_t* field = field_.sq_.data();
  if (last_changed_ < first_changed_) return;
  const int j_first = static_cast<int>(first_changed_ / nx), j_last = static_cast<int>(last_changed_ / nx);
  for (int j = j_first; j <= j_last; ++j) {
    // one run per row, from its first column to recompute to its last: the
    // line scans go 16 columns at a time, and a column recomputed without
    // need comes out as it was
    const std::int64_t row = std::int64_t(j) * nx;
    int x0 = nx, x1 = -1;
    for (int i = 0; i < nx; ++i) {
      const auto column = static_cast<std::size_t>(row + i);
      if (recompute_[column]) {
        x0 = std::min(x0, i);
        x1 = i;
      }
      recompute_[column] = 0;
      low_[column] = kUnchanged;
      k_lo_[column] = k_hi_[column] = -1;
    }
    if (x1 < x0) continue;
    const std::size_t bytes = sizeof(std::int32_t) * static_cast<std::size_t>(x1 - x0 + 1);
    for (int k = 0; k < nz; ++k)
      std::memcpy(field + k * plane + row + x0, slabs_.data() + k * plane + row + x0, bytes);
    passes_->columns(field, j, x0, x1 - x0 + 1);
  }
}

}  // namespace vsnet

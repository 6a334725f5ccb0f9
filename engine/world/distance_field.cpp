#include "vsnet/world/distance_field.h"
#include "vsnet/world/edt_passes.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace vsnet {

// ---------------------------------------------------------------------------
// VoxelGrid

VoxelGrid::VoxelGrid(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double voxel_size)
    : origin_(min), voxel_size_(voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size))
    throw std::invalid_argument("VoxelGrid: voxel_size must be positive and finite");
  if (!min.allFinite() || !max.allFinite() || !((max - min).array() > 0.0).all())
    throw std::invalid_argument("VoxelGrid: bounds must be finite with max > min on every axis");
  for (int a = 0; a < 3; ++a) {
    // the tolerance keeps 2.0 / 0.02 at 100 voxels, not 101 from rounding
    const double n = std::ceil((max[a] - min[a]) / voxel_size - 1e-9);
    if (n > 1e9) throw std::invalid_argument("VoxelGrid: too many voxels along an axis");
    dims_[a] = std::max(1, static_cast<int>(n));
  }
  occupancy_.assign(static_cast<std::size_t>(size()), 0);
}

Eigen::Vector3i VoxelGrid::voxel_of(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = (p - origin_) / voxel_size_;
  // clamp before the cast so that far points stay representable
  Eigen::Vector3i v;
  for (int a = 0; a < 3; ++a) v[a] = static_cast<int>(std::floor(std::clamp(u[a], -1e9, 1e9)));
  return v;
}

Eigen::Vector3d VoxelGrid::centre(const Eigen::Vector3i& v) const {
  return origin_ + voxel_size_ * (v.cast<double>().array() + 0.5).matrix();
}

std::int64_t VoxelGrid::count_occupied() const {
  std::int64_t n = 0;
  for (std::uint8_t b : occupancy_) n += b != 0;
  return n;
}

// ---------------------------------------------------------------------------
// The squared EDT
//
// Three separable passes (Saito-Toriwaki / Meijster), each along one axis and
// in place in the output array:
//   x  per row, the squared 1-D distance to the nearest occupied voxel of the
//      row: runs between occupied voxels are filled by plain loops, which the
//      compiler vectorises;
//   y  per z-slab, the lower envelope of the parabolas (u - i)^2 + f(i);
//   z  per y-row, the same along z, with the floor (when occupied) as one
//      more parabola of height 0 at k = -1.
// The two envelope passes run 16 adjacent x-columns in lockstep, one per lane
// of an AVX-512 register, so every load and store is 64 contiguous bytes and
// nothing is transposed. Each lane keeps its own Meijster stack; a pop is a
// masked gather. A stack walk is a chain of dependent gathers, so kTiles
// groups of 16 columns run interleaved to give the core independent work.
// With AVX2 but not AVX-512 the same scan runs 8 lanes a tile (about 1.5x
// the time). Without either (or on grids too long for the float separator)
// the columns go through the scalar scan, 16 at a time copied into
// contiguous lines: the same result, 3-5x slower at 256^3 (measured here with
// VSNET_EDT_KERNEL=scalar: 149-220 ms; 536 ms when it took one strided
// column at a time).

namespace {

constexpr std::int32_t kFar = DistanceField::kFar;
// "no obstacle" inside the passes: every real squared distance is below it
// (check_dims), and kNone plus a squared offset still fits in 31 bits
constexpr std::int32_t kNone = 1 << 30;
constexpr int kLanes = 16;
// groups of 16 columns interleaved; measured at 256^3 on one thread: 2 groups
// 50 ms, 4 groups 39 ms (with separate link and height arrays, before the
// 64-bit records: 1 group 69 ms, 8 groups 71 ms, the registers spill)
constexpr int kTiles = 4;

// The largest squared distance across a grid; the floor layer sits one voxel
// below k = 0: distances up to nz along z.
std::int64_t worst_squared(const Eigen::Vector3i& d, bool floor) {
  const std::int64_t dz = floor ? d.z() : d.z() - 1;
  return std::int64_t(d.x() - 1) * (d.x() - 1) + std::int64_t(d.y() - 1) * (d.y() - 1) + dz * dz;
}

void check_dims(const VoxelGrid& grid) {
  const Eigen::Vector3i& d = grid.dims();
  // also leaves room for u * u + f in the envelope scans and kNone + o^2
  if (worst_squared(d, grid.floor_occupied()) >= (std::int64_t(1) << 30))
    throw std::invalid_argument("DistanceField: grid of " + std::to_string(d.x()) + " x " +
                                std::to_string(d.y()) + " x " + std::to_string(d.z()) +
                                " voxels is too long for 32-bit squared distances");
}

// Whether the lockstep scan's float separators are exact on this grid: every
// numerator u^2 - s^2 + f(u) - f(s) is below nx^2 + ny^2 + (nz + 1)^2, and a
// float holds every integer below 2^24 exactly.
bool fits_float_separator(const VoxelGrid& grid) {
  const Eigen::Vector3i& d = grid.dims();
  const std::int64_t dz = d.z() + 1;
  const std::int64_t worst = std::int64_t(d.x()) * d.x() + std::int64_t(d.y()) * d.y() + dz * dz;
  return worst < (std::int64_t(1) << 24);
}

// --- pass x ---------------------------------------------------------------

// First index in [i, n) of a nonzero (occupied) byte, n if none; eight bytes
// at a time.
int next_occupied(const std::uint8_t* o, int i, int n) {
  if constexpr (std::endian::native == std::endian::little) {
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, o + i, 8);
      if (w) return i + std::countr_zero(w) / 8;
    }
  }
  for (; i < n; ++i)
    if (o[i]) return i;
  return n;
}

// First index in [i, n) of a zero (free) byte, n if none.
int next_free(const std::uint8_t* o, int i, int n) {
  if constexpr (std::endian::native == std::endian::little) {
    constexpr std::uint64_t kOnes = 0x0101010101010101ull, kHighs = 0x8080808080808080ull;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, o + i, 8);
      // the lowest flagged byte is the first zero byte (borrows only flag
      // bytes above a real zero)
      const std::uint64_t zero = (w - kOnes) & ~w & kHighs;
      if (zero) return i + std::countr_zero(zero) / 8;
    }
  }
  for (; i < n; ++i)
    if (!o[i]) return i;
  return n;
}

// Squared 1-D distances of one row of n voxels: kNone in a row without any
// occupied voxel. The free run [i, j) lies between the occupied voxels
// `left` (-1: none) and j (j == n: none).
void row_pass(const std::uint8_t* o, std::int32_t* out, int n) {
  int left = -1;
  for (int i = 0; i < n;) {
    const int j = next_occupied(o, i, n);
    if (left < 0 && j == n) {
      std::fill(out + i, out + j, kNone);
    } else if (left < 0) {
      for (int u = i; u < j; ++u) out[u] = (j - u) * (j - u);
    } else if (j == n) {
      for (int u = i; u < j; ++u) out[u] = (u - left) * (u - left);
    } else {
      const int mid = std::min(j, (left + j) / 2 + 1);  // [i, mid) nearer left
      for (int u = i; u < mid; ++u) out[u] = (u - left) * (u - left);
      for (int u = mid; u < j; ++u) out[u] = (j - u) * (j - u);
    }
    if (j == n) break;
    const int k = next_free(o, j, n);
    std::fill(out + j, out + k, 0);
    left = k - 1;
    i = k;
  }
}

// --- the envelope along y or z ---------------------------------------------

// Scratch for the scalar lower envelope of one line.
struct Envelope {
  std::vector<std::int32_t> s;   // apex index of each parabola kept
  std::vector<std::int32_t> fs;  // its height f(s)
  std::vector<std::int32_t> t;   // first index where it is the lowest
  std::vector<double> inv2;      // 1 / (2 k): a multiply instead of an integer division
  explicit Envelope(int n) : s(n), fs(n), t(n), inv2(n + 1) {
    for (int k = 1; k <= n; ++k) inv2[k] = 1.0 / (2.0 * k);
  }
};

// Meijster's second phase on one contiguous line of n values, in place:
// out(u) = min_i (u - i)^2 + f(i), with f >= kNone meaning "none" (a line
// with none stays as it is). Exact in 32-bit integers because the caller
// checked that every squared distance across the grid fits (see check_dims).
void envelope_line(std::int32_t* line, int n, Envelope& e) {
  std::int32_t* s = e.s.data();
  std::int32_t* fs = e.fs.data();
  std::int32_t* t = e.t.data();
  int q = -1;
  for (int u = 0; u < n; ++u) {
    const std::int32_t fu = line[u];
    if (fu >= kNone) continue;
    // drop parabolas that u is below at the start of their own region
    while (q >= 0) {
      const std::int32_t a = t[q] - s[q], b = t[q] - u;
      if (a * a + fs[q] <= b * b + fu) break;
      --q;
    }
    if (q < 0) {
      q = 0;
      s[0] = u;
      fs[0] = fu;
      t[0] = 0;
    } else {
      // first index where u is strictly lower than s[q] (Meijster's Sep + 1);
      // the numerator is >= 0 because s[q] is not above u at t[q] >= 0
      const std::int32_t i = s[q];
      const std::int32_t num = u * u - i * i + fu - fs[q];
      // floor(num / (2 (u - i))) by the reciprocal: num < 2^31, so the
      // product is off by far less than 1 / (2 n) and at most one step low
      // (when the quotient is an integer); one exact check corrects it
      std::int32_t w = static_cast<std::int32_t>(num * e.inv2[u - i]);
      if (std::int64_t(w + 1) * (2 * (u - i)) <= num) ++w;
      ++w;
      if (w < n) {
        ++q;
        s[q] = u;
        fs[q] = fu;
        t[q] = w;
      }
    }
  }
  if (q < 0) return;  // nothing on this line
  // fill segment by segment (a plain loop per segment, no branch per voxel)
  int end = n;
  for (; q >= 0; --q) {
    const std::int32_t sq = s[q], f = fs[q];
    for (int u = t[q]; u < end; ++u) line[u] = (u - sq) * (u - sq) + f;
    end = t[q];
  }
}

// What an envelope pass does besides the envelope itself.
struct LineKind {
  bool floor;  // a parabola of height 0 at index -1 (the floor under z)
  bool final;  // the last pass: "none" becomes kFar
};

// The scalar scan over the columns x0 .. x0 + w - 1 (w <= kLanes): copied
// row by row into contiguous lines (each row's w values are one cache line,
// where a column at a time would touch a line per voxel), solved, copied
// back. `lines` holds kLanes lines of n + 1; the floor is element 0 of a line.
void envelope_block(std::int32_t* first, int x0, int w, std::ptrdiff_t stride, int n, LineKind kind,
                    std::int32_t* lines, Envelope& e) {
  const int off = kind.floor ? 1 : 0, len = n + off;
  for (int u = 0; u < n; ++u) {
    const std::int32_t* row = first + u * stride + x0;
    for (int c = 0; c < w; ++c) lines[c * len + u + off] = row[c];
  }
  for (int c = 0; c < w; ++c) {
    if (off) lines[c * len] = 0;
    envelope_line(lines + c * len, len, e);
  }
  for (int u = 0; u < n; ++u) {
    std::int32_t* row = first + u * stride + x0;
    for (int c = 0; c < w; ++c) {
      const std::int32_t v = lines[c * len + u + off];
      row[c] = kind.final && v >= kNone ? kFar : v;
    }
  }
}

#if defined(__GNUC__) && defined(__x86_64__)
// the lockstep kernels (AVX-512 and AVX2), each compiled for its own ISA and
// picked at run time by pick_kernel()
#define VSNET_EDT_SIMD_KERNELS 1
// Lanes in m step down their stacks (see envelope_tiles_avx512): the record
// at the row of the current apex holds the parabola under it. One 64-bit
// record per lane halves the gathered elements against separate link and
// height arrays (the gathers are what this scan spends its time on).
__attribute__((target("avx512f"), always_inline)) inline void pop_lanes(__m512i& s, __m512i& f, __m512i& t,
                                                                        __mmask16 m, const std::int64_t* rec) {
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i at = _mm512_add_epi32(_mm512_slli_epi32(_mm512_add_epi32(s, _mm512_set1_epi32(1)), 4), lane);
  const __m512i zero = _mm512_setzero_si512();
  const __m512i r0 = _mm512_mask_i32gather_epi64(zero, __mmask8(m), _mm512_castsi512_si256(at), rec, 8);
  const __m512i r1 = _mm512_mask_i32gather_epi64(zero, __mmask8(m >> 8), _mm512_extracti64x4_epi64(at, 1), rec, 8);
  // dwords of r0, r1: link, height of lanes 0-7, then of lanes 8-15
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i l = _mm512_permutex2var_epi32(r0, even, r1);
  f = _mm512_mask_mov_epi32(f, m, _mm512_permutex2var_epi32(r0, _mm512_add_epi32(even, _mm512_set1_epi32(1)), r1));
  s = _mm512_mask_sub_epi32(s, m, _mm512_srli_epi32(l, 16), _mm512_set1_epi32(2));
  t = _mm512_mask_and_epi32(t, m, l, _mm512_set1_epi32(0xFFFF));
}

// Stores the records of 16 lanes (link, height) at rec.
__attribute__((target("avx512f"), always_inline)) inline void store_records(std::int64_t* rec, __m512i link,
                                                                            __m512i height) {
  const __m512i lo = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const __m512i hi = _mm512_add_epi32(lo, _mm512_set1_epi32(8));
  _mm512_storeu_si512(rec, _mm512_permutex2var_epi32(link, lo, height));
  _mm512_storeu_si512(rec + 8, _mm512_permutex2var_epi32(link, hi, height));
}

// The lockstep scan over T <= kTiles groups of 16 columns, in place. Tile k starts
// at col[k] (row u at col[k] + u * stride) and covers the lanes in mask[k]
// (0: no such tile; col[k] must still be a valid address). `rec` is scratch of
// T * (n + 1) * 16 records: row r = apex + 1 of tile k holds, for the
// parabola with apex r - 1, the one under it on the lane's stack: (its apex +
// 2) << 16 | its region start in the low 32 bits, its height in the high 32.
// The stack top (apex s, height f, region start t) stays in registers; s = -2
// is an empty stack, s = -1 the floor.
template <int T>
__attribute__((target("avx512f"))) void envelope_tiles_avx512(std::int32_t* const* col, const __mmask16* mask,
                                                              std::ptrdiff_t stride, int n, LineKind kind,
                                                              std::int64_t* rec) {
  const __m512i none = _mm512_set1_epi32(kNone), minus1 = _mm512_set1_epi32(-1);
  const __m512i one = _mm512_set1_epi32(1), two = _mm512_set1_epi32(2);
  const __m512i vn = _mm512_set1_epi32(n);
  const std::ptrdiff_t tile_rows = std::ptrdiff_t(n + 1) * kLanes;
  __m512i s[T], f[T], t[T];
  for (int k = 0; k < T; ++k) {
    s[k] = _mm512_set1_epi32(kind.floor ? -1 : -2);
    f[k] = _mm512_setzero_si512();
    t[k] = _mm512_setzero_si512();
    // under the floor (or an empty stack): nothing
    std::fill(rec + k * tile_rows, rec + k * tile_rows + kLanes, 0);
  }
  const int ahead = 8;  // rows prefetched ahead: the z pass strides by a whole plane
  for (int u = 0; u < n; ++u) {
    const __m512i vu = _mm512_set1_epi32(u);
    __m512i fu[T];
    __mmask16 valid[T];
    for (int k = 0; k < T; ++k) {
      if (u + ahead < n) _mm_prefetch(reinterpret_cast<const char*>(col[k] + (u + ahead) * stride), _MM_HINT_T0);
      fu[k] = _mm512_mask_loadu_epi32(none, mask[k], col[k] + u * stride);
      valid[k] = _mm512_cmplt_epi32_mask(fu[k], none);
    }
    // drop the parabolas that u is below at the start of their own region
    for (;;) {
      __mmask16 drop[T];
      __mmask16 any = 0;
      for (int k = 0; k < T; ++k) {
        const __mmask16 has = _mm512_mask_cmpge_epi32_mask(valid[k], s[k], minus1);
        const __m512i a = _mm512_sub_epi32(t[k], s[k]), b = _mm512_sub_epi32(t[k], vu);
        const __m512i above = _mm512_add_epi32(_mm512_mullo_epi32(a, a), f[k]);
        const __m512i under = _mm512_add_epi32(_mm512_mullo_epi32(b, b), fu[k]);
        drop[k] = _mm512_mask_cmpgt_epi32_mask(has, above, under);
        any |= drop[k];
      }
      if (!any) break;
      for (int k = 0; k < T; ++k) pop_lanes(s[k], f[k], t[k], drop[k], rec + k * tile_rows);
    }
    // push u where its region starts inside the line: at Meijster's Sep + 1,
    // floor(num / den) by a float division corrected to the exact floor
    for (int k = 0; k < T; ++k) {
      const __mmask16 has = _mm512_mask_cmpge_epi32_mask(valid[k], s[k], minus1);
      const __m512i num = _mm512_sub_epi32(
          _mm512_add_epi32(_mm512_sub_epi32(_mm512_mullo_epi32(vu, vu), _mm512_mullo_epi32(s[k], s[k])), fu[k]), f[k]);
      const __m512i den = _mm512_slli_epi32(_mm512_sub_epi32(vu, s[k]), 1);
      __m512i w = _mm512_cvttps_epi32(_mm512_div_ps(_mm512_cvtepi32_ps(num), _mm512_cvtepi32_ps(den)));
      w = _mm512_mask_sub_epi32(w, _mm512_cmpgt_epi32_mask(_mm512_mullo_epi32(w, den), num), w, one);
      w = _mm512_mask_add_epi32(w, _mm512_cmple_epi32_mask(_mm512_mullo_epi32(_mm512_add_epi32(w, one), den), num),
                                w, one);
      w = _mm512_maskz_add_epi32(has, w, one);  // an empty stack: u rules from 0
      const __mmask16 push = _mm512_mask_cmplt_epi32_mask(valid[k], w, vn);
      const std::ptrdiff_t row = k * tile_rows + std::ptrdiff_t(u + 1) * kLanes;
      store_records(rec + row, _mm512_or_si512(_mm512_slli_epi32(_mm512_add_epi32(s[k], two), 16), t[k]), f[k]);
      s[k] = _mm512_mask_mov_epi32(s[k], push, vu);
      f[k] = _mm512_mask_mov_epi32(f[k], push, fu[k]);
      t[k] = _mm512_mask_mov_epi32(t[k], push, w);
    }
  }
  // fill from the end: a lane pops while u lies before its top's region
  const __m512i empty = _mm512_set1_epi32(kind.final ? kFar : kNone);
  for (int u = n - 1; u >= 0; --u) {
    const __m512i vu = _mm512_set1_epi32(u);
    for (;;) {
      __mmask16 drop[T];
      __mmask16 any = 0;
      for (int k = 0; k < T; ++k) {
        drop[k] = _mm512_cmpgt_epi32_mask(t[k], vu);
        any |= drop[k];
      }
      if (!any) break;
      for (int k = 0; k < T; ++k) pop_lanes(s[k], f[k], t[k], drop[k], rec + k * tile_rows);
    }
    for (int k = 0; k < T; ++k) {
      const __m512i d = _mm512_sub_epi32(vu, s[k]);
      const __m512i v = _mm512_add_epi32(_mm512_mullo_epi32(d, d), f[k]);
      const __mmask16 has = _mm512_cmpge_epi32_mask(s[k], minus1);
      _mm512_mask_storeu_epi32(col[k] + u * stride, mask[k], _mm512_mask_mov_epi32(empty, has, v));
    }
  }
}
// The same scan in AVX2 for CPUs without AVX-512: 8 lanes a tile, lane masks
// as vectors. Tile k covers the lanes set in mask[k] (all-zero: no such tile).
constexpr int kLanesAvx2 = 8;
// measured at 256^3 on one thread (VSNET_EDT_KERNEL=avx2 on this Zen 4): 1 tile
// 126 ms, 2 tiles 75, 3 tiles 63, 4 tiles 56, 6 tiles 67, 8 tiles 63
constexpr int kTilesAvx2 = 4;

__attribute__((target("avx2"), always_inline)) inline void pop_lanes_avx2(__m256i& s, __m256i& f, __m256i& t,
                                                                         __m256i m, const std::int64_t* rec) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i at = _mm256_add_epi32(_mm256_slli_epi32(_mm256_add_epi32(s, _mm256_set1_epi32(1)), 3), lane);
  const __m256i zero = _mm256_setzero_si256();
  const auto base = reinterpret_cast<const long long*>(rec);
  const __m256i r0 = _mm256_mask_i32gather_epi64(zero, base, _mm256_castsi256_si128(at),
                                                 _mm256_cvtepi32_epi64(_mm256_castsi256_si128(m)), 8);
  const __m256i r1 = _mm256_mask_i32gather_epi64(zero, base, _mm256_extracti128_si256(at, 1),
                                                 _mm256_cvtepi32_epi64(_mm256_extracti128_si256(m, 1)), 8);
  // [l0 f0 .. l3 f3], [l4 f4 .. l7 f7] -> links and heights of lanes 0-7
  const __m256i split = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m256i p0 = _mm256_permutevar8x32_epi32(r0, split), p1 = _mm256_permutevar8x32_epi32(r1, split);
  const __m256i l = _mm256_permute2x128_si256(p0, p1, 0x20);
  f = _mm256_blendv_epi8(f, _mm256_permute2x128_si256(p0, p1, 0x31), m);
  s = _mm256_blendv_epi8(s, _mm256_sub_epi32(_mm256_srli_epi32(l, 16), _mm256_set1_epi32(2)), m);
  t = _mm256_blendv_epi8(t, _mm256_and_si256(l, _mm256_set1_epi32(0xFFFF)), m);
}

__attribute__((target("avx2"))) void envelope_tiles_avx2(std::int32_t* const* col, const __m256i* mask,
                                                         std::ptrdiff_t stride, int n, LineKind kind,
                                                         std::int64_t* rec) {
  const __m256i none = _mm256_set1_epi32(kNone), minus2 = _mm256_set1_epi32(-2);
  const __m256i one = _mm256_set1_epi32(1), two = _mm256_set1_epi32(2);
  const __m256i vn = _mm256_set1_epi32(n);
  const std::ptrdiff_t tile_rows = std::ptrdiff_t(n + 1) * kLanesAvx2;
  __m256i s[kTilesAvx2], f[kTilesAvx2], t[kTilesAvx2];
  for (int k = 0; k < kTilesAvx2; ++k) {
    s[k] = _mm256_set1_epi32(kind.floor ? -1 : -2);
    f[k] = _mm256_setzero_si256();
    t[k] = _mm256_setzero_si256();
    std::fill(rec + k * tile_rows, rec + k * tile_rows + kLanesAvx2, 0);
  }
  const int ahead = 8;
  for (int u = 0; u < n; ++u) {
    const __m256i vu = _mm256_set1_epi32(u);
    __m256i fu[kTilesAvx2], valid[kTilesAvx2];
    for (int k = 0; k < kTilesAvx2; ++k) {
      if (u + ahead < n) _mm_prefetch(reinterpret_cast<const char*>(col[k] + (u + ahead) * stride), _MM_HINT_T0);
      fu[k] = _mm256_blendv_epi8(none, _mm256_maskload_epi32(col[k] + u * stride, mask[k]), mask[k]);
      valid[k] = _mm256_cmpgt_epi32(none, fu[k]);
    }
    for (;;) {
      __m256i drop[kTilesAvx2];
      __m256i any = _mm256_setzero_si256();
      for (int k = 0; k < kTilesAvx2; ++k) {
        const __m256i has = _mm256_and_si256(valid[k], _mm256_cmpgt_epi32(s[k], minus2));
        const __m256i a = _mm256_sub_epi32(t[k], s[k]), b = _mm256_sub_epi32(t[k], vu);
        const __m256i above = _mm256_add_epi32(_mm256_mullo_epi32(a, a), f[k]);
        const __m256i under = _mm256_add_epi32(_mm256_mullo_epi32(b, b), fu[k]);
        drop[k] = _mm256_and_si256(has, _mm256_cmpgt_epi32(above, under));
        any = _mm256_or_si256(any, drop[k]);
      }
      if (_mm256_testz_si256(any, any)) break;
      for (int k = 0; k < kTilesAvx2; ++k) pop_lanes_avx2(s[k], f[k], t[k], drop[k], rec + k * tile_rows);
    }
    for (int k = 0; k < kTilesAvx2; ++k) {
      const __m256i has = _mm256_and_si256(valid[k], _mm256_cmpgt_epi32(s[k], minus2));
      const __m256i num = _mm256_sub_epi32(
          _mm256_add_epi32(_mm256_sub_epi32(_mm256_mullo_epi32(vu, vu), _mm256_mullo_epi32(s[k], s[k])), fu[k]), f[k]);
      const __m256i den = _mm256_slli_epi32(_mm256_sub_epi32(vu, s[k]), 1);
      __m256i w = _mm256_cvttps_epi32(_mm256_div_ps(_mm256_cvtepi32_ps(num), _mm256_cvtepi32_ps(den)));
      // the exact floor: a comparison is -1 where true
      w = _mm256_add_epi32(w, _mm256_cmpgt_epi32(_mm256_mullo_epi32(w, den), num));
      w = _mm256_sub_epi32(w, _mm256_andnot_si256(
                                  _mm256_cmpgt_epi32(_mm256_mullo_epi32(_mm256_add_epi32(w, one), den), num),
                                  _mm256_set1_epi32(-1)));
      w = _mm256_and_si256(_mm256_add_epi32(w, one), has);  // an empty stack: u rules from 0
      const __m256i push = _mm256_and_si256(valid[k], _mm256_cmpgt_epi32(vn, w));
      const __m256i link = _mm256_or_si256(_mm256_slli_epi32(_mm256_add_epi32(s[k], two), 16), t[k]);
      const __m256i lo = _mm256_unpacklo_epi32(link, f[k]), hi = _mm256_unpackhi_epi32(link, f[k]);
      std::int64_t* row = rec + k * tile_rows + std::ptrdiff_t(u + 1) * kLanesAvx2;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(row), _mm256_permute2x128_si256(lo, hi, 0x20));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + 4), _mm256_permute2x128_si256(lo, hi, 0x31));
      s[k] = _mm256_blendv_epi8(s[k], vu, push);
      f[k] = _mm256_blendv_epi8(f[k], fu[k], push);
      t[k] = _mm256_blendv_epi8(t[k], w, push);
    }
  }
  const __m256i empty = _mm256_set1_epi32(kind.final ? kFar : kNone);
  for (int u = n - 1; u >= 0; --u) {
    const __m256i vu = _mm256_set1_epi32(u);
    for (;;) {
      __m256i drop[kTilesAvx2];
      __m256i any = _mm256_setzero_si256();
      for (int k = 0; k < kTilesAvx2; ++k) {
        drop[k] = _mm256_cmpgt_epi32(t[k], vu);
        any = _mm256_or_si256(any, drop[k]);
      }
      if (_mm256_testz_si256(any, any)) break;
      for (int k = 0; k < kTilesAvx2; ++k) pop_lanes_avx2(s[k], f[k], t[k], drop[k], rec + k * tile_rows);
    }
    for (int k = 0; k < kTilesAvx2; ++k) {
      const __m256i d = _mm256_sub_epi32(vu, s[k]);
      const __m256i v = _mm256_add_epi32(_mm256_mullo_epi32(d, d), f[k]);
      const __m256i has = _mm256_cmpgt_epi32(s[k], minus2);
      _mm256_maskstore_epi32(col[k] + u * stride, mask[k], _mm256_blendv_epi8(empty, v, has));
    }
  }
}
#endif

// Per-thread scratch of an envelope pass.
struct EnvelopeScratch {
  Envelope env;
  std::vector<std::int32_t> lines;
  std::vector<std::int64_t> rec;
  explicit EnvelopeScratch(int n)
      : env(n + 1),
        lines(std::size_t(kLanes) * (n + 1)),
        rec(std::size_t(kTiles) * (n + 1) * kLanes) {}
};

// Which envelope scan: the widest the CPU has, where the grid allows the
// float separator. VSNET_EDT_KERNEL=scalar|avx2 in the environment forces a
// narrower one: the tests run every kernel against brute force this way.
enum class Kernel { Scalar, Avx2, Avx512 };

Kernel pick_kernel(const VoxelGrid& grid) {
#ifdef VSNET_EDT_SIMD_KERNELS
  static const bool avx512 = __builtin_cpu_supports("avx512f"), avx2 = __builtin_cpu_supports("avx2");
  const char* forced = std::getenv("VSNET_EDT_KERNEL");
  const std::string_view want = forced != nullptr ? forced : "";
  if (want == "scalar" || !fits_float_separator(grid)) return Kernel::Scalar;
  if (avx512 && want != "avx2") return Kernel::Avx512;
  return avx2 ? Kernel::Avx2 : Kernel::Scalar;
#else
  (void)grid;
  return Kernel::Scalar;
#endif
}

// The envelope along one axis of the nx columns that start at `first`
// (column x at first + x, row u at + u * stride), n rows.
void envelope_columns(std::int32_t* first, int nx, std::ptrdiff_t stride, int n, LineKind kind, Kernel kernel,
                      EnvelopeScratch& scratch) {
#ifdef VSNET_EDT_SIMD_KERNELS
  if (kernel == Kernel::Avx512) {
    constexpr int kGroup = kTiles * kLanes;
    for (int x0 = 0; x0 < nx; x0 += kGroup) {
      std::int32_t* col[kTiles];
      __mmask16 mask[kTiles];
      for (int k = 0; k < kTiles; ++k) {
        const int left = nx - (x0 + k * kLanes);  // columns of this tile inside the row
        col[k] = left > 0 ? first + x0 + k * kLanes : first;
        mask[k] = left >= kLanes ? __mmask16(0xFFFF) : left > 0 ? __mmask16((1u << left) - 1) : __mmask16(0);
      }
      // the last group of a row runs only the tiles it has (at 100^3: 3 of 4)
      const int tiles = std::min(kTiles, (nx - x0 + kLanes - 1) / kLanes);
      static_assert(kTiles == 4, "one instantiation per tile count");
      std::int64_t* rec = scratch.rec.data();
      switch (tiles) {
        case 1: envelope_tiles_avx512<1>(col, mask, stride, n, kind, rec); break;
        case 2: envelope_tiles_avx512<2>(col, mask, stride, n, kind, rec); break;
        case 3: envelope_tiles_avx512<3>(col, mask, stride, n, kind, rec); break;
        default: envelope_tiles_avx512<4>(col, mask, stride, n, kind, rec); break;
      }
    }
    return;
  }
  if (kernel == Kernel::Avx2) {
    constexpr int kGroup = kTilesAvx2 * kLanesAvx2;
    for (int x0 = 0; x0 < nx; x0 += kGroup) {
      std::int32_t* col[kTilesAvx2];
      alignas(32) std::int32_t lanes[kTilesAvx2][kLanesAvx2];
      __m256i mask[kTilesAvx2];
      for (int k = 0; k < kTilesAvx2; ++k) {
        const int left = nx - (x0 + k * kLanesAvx2);
        col[k] = left > 0 ? first + x0 + k * kLanesAvx2 : first;
        for (int L = 0; L < kLanesAvx2; ++L) lanes[k][L] = L < left ? -1 : 0;
        std::memcpy(&mask[k], lanes[k], sizeof(mask[k]));
      }
      envelope_tiles_avx2(col, mask, stride, n, kind, scratch.rec.data());
    }
    return;
  }
#endif
  (void)kernel;
  for (int x0 = 0; x0 < nx; x0 += kLanes)
    envelope_block(first, x0, std::min(kLanes, nx - x0), stride, n, kind, scratch.lines.data(), scratch.env);
}

// Runs body(begin, end) over [0, count) split into `threads` contiguous parts.
template <class Body>
void split(int count, int threads, Body body) {
  threads = std::max(1, std::min(threads, count));
  if (threads == 1) return body(0, count);
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(body, int(std::int64_t(count) * t / threads), int(std::int64_t(count) * (t + 1) / threads));
  for (auto& th : pool) th.join();
}

}  // namespace

DistanceField::DistanceField(VoxelGrid grid) : DistanceField(std::move(grid), 1) {}

bool DistanceField::supports(const Eigen::Vector3i& dims) {
  if ((dims.array() < 1).any() || (dims.array() > (1 << 20)).any()) return false;
  return worst_squared(dims, /*floor=*/true) < (std::int64_t(1) << 30);
}

DistanceField::DistanceField(VoxelGrid grid, int threads) : grid_(std::move(grid)) {
  if (threads < 1) throw std::invalid_argument("DistanceField: threads must be >= 1");
  if (grid_.size() == 0) return;
  check_dims(grid_);
  sq_.resize(static_cast<std::size_t>(grid_.size()));  // uninitialised: every pass writes it all
  std::int32_t* g = sq_.data();
  const int nx = grid_.dims().x(), ny = grid_.dims().y(), nz = grid_.dims().z();
  const std::ptrdiff_t plane = std::ptrdiff_t(nx) * ny;
  const std::uint8_t* occ = grid_.data().data();
  const Kernel kernel = pick_kernel(grid_);
  // x: rows, in order of memory
  split(ny * nz, threads, [&](int begin, int end) {
    for (int r = begin; r < end; ++r) row_pass(occ + std::ptrdiff_t(r) * nx, g + std::ptrdiff_t(r) * nx, nx);
  });
  // y: z-slabs (each slab stays in cache). A slab without an occupied voxel
  // is kNone throughout after the x pass (a row with one is finite from its
  // first voxel on) and its envelope leaves it so: skipped (a third of the
  // slabs of a table-top cell, above the obstacles)
  if (ny > 1) {
    auto empty_slab = [&](int k) {
      for (int j = 0; j < ny; ++j)
        if (g[k * plane + std::ptrdiff_t(j) * nx] < kNone) return false;
      return true;
    };
    split(nz, threads, [&](int begin, int end) {
      EnvelopeScratch scratch(ny);
      for (int k = begin; k < end; ++k)
        if (!empty_slab(k)) envelope_columns(g + k * plane, nx, nx, ny, {false, false}, kernel, scratch);
    });
  }
  // z: y-rows of columns, with the floor
  split(ny, threads, [&](int begin, int end) {
    EnvelopeScratch scratch(nz);
    for (int j = begin; j < end; ++j)
      envelope_columns(g + std::ptrdiff_t(j) * nx, nx, plane, nz, {grid_.floor_occupied(), true}, kernel, scratch);
  });
}

double DistanceField::distance_at(const Eigen::Vector3i& v) const {
  return grid_.voxel_size() * std::sqrt(static_cast<double>(squared_voxels(v.x(), v.y(), v.z())));
}

namespace {

// The cell of the trilinear interpolant containing p: lower corner i0, upper
// i1 (equal on an axis of one voxel), fraction f in [0, 1], and whether p was
// clamped on each axis (the interpolant is flat there).
struct Cell {
  Eigen::Vector3i i0, i1;
  Eigen::Vector3d f;
  bool clamped[3];
};

Cell locate(const VoxelGrid& grid, const Eigen::Vector3d& p) {
  Cell c;
  const Eigen::Vector3d u = (p - grid.origin()) / grid.voxel_size() - Eigen::Vector3d::Constant(0.5);
  for (int a = 0; a < 3; ++a) {
    const int n = grid.dims()[a];
    double x = u[a];
    c.clamped[a] = !(x >= 0.0 && x <= n - 1);  // also catches NaN
    if (!(x > 0.0)) x = 0.0;
    if (x > n - 1) x = n - 1;
    int i = std::min(static_cast<int>(x), std::max(n - 2, 0));
    c.i0[a] = i;
    c.i1[a] = std::min(i + 1, n - 1);
    c.f[a] = n == 1 ? 0.0 : x - i;
  }
  return c;
}

}  // namespace

double DistanceField::distance(const Eigen::Vector3d& p) const {
  if (sq_.empty()) return 0.0;
  const Cell c = locate(grid_, p);
  double corner[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        corner[dz][dy][dx] = std::sqrt(static_cast<double>(
            sq_[grid_.index(dx ? c.i1.x() : c.i0.x(), dy ? c.i1.y() : c.i0.y(), dz ? c.i1.z() : c.i0.z())]));
  const double fx = c.f.x(), fy = c.f.y(), fz = c.f.z();
  double plane[2];
  for (int dz = 0; dz < 2; ++dz) {
    const double y0 = corner[dz][0][0] + fx * (corner[dz][0][1] - corner[dz][0][0]);
    const double y1 = corner[dz][1][0] + fx * (corner[dz][1][1] - corner[dz][1][0]);
    plane[dz] = y0 + fy * (y1 - y0);
  }
  return grid_.voxel_size() * (plane[0] + fz * (plane[1] - plane[0]));
}

Eigen::Vector3d DistanceField::gradient(const Eigen::Vector3d& p) const {
  if (sq_.empty()) return Eigen::Vector3d::Zero();
  const Cell c = locate(grid_, p);
  double v[2][2][2];  // [z][y][x] distances in voxels
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        v[dz][dy][dx] = std::sqrt(static_cast<double>(
            sq_[grid_.index(dx ? c.i1.x() : c.i0.x(), dy ? c.i1.y() : c.i0.y(), dz ? c.i1.z() : c.i0.z())]));
  const double fx = c.f.x(), fy = c.f.y(), fz = c.f.z();
  auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
  // d/dx: bilinear in (y, z) of the x-differences; likewise for y and z. In
  // voxel units per voxel, which is metres per metre.
  Eigen::Vector3d g;
  g.x() = lerp(lerp(v[0][0][1] - v[0][0][0], v[0][1][1] - v[0][1][0], fy),
               lerp(v[1][0][1] - v[1][0][0], v[1][1][1] - v[1][1][0], fy), fz);
  g.y() = lerp(lerp(v[0][1][0] - v[0][0][0], v[0][1][1] - v[0][0][1], fx),
               lerp(v[1][1][0] - v[1][0][0], v[1][1][1] - v[1][0][1], fx), fz);
  g.z() = lerp(lerp(v[1][0][0] - v[0][0][0], v[1][0][1] - v[0][0][1], fx),
               lerp(v[1][1][0] - v[0][1][0], v[1][1][1] - v[0][1][1], fx), fy);
  for (int a = 0; a < 3; ++a)
    if (c.clamped[a] || c.i0[a] == c.i1[a]) g[a] = 0.0;
  return g;
}

}  // namespace vsnet

// ---------------------------------------------------------------------------
// The passes on parts of a grid (edt_passes.h): the constructor's line scans,
// called on one slab or on a run of columns.

namespace vsnet::edt {

struct Passes::Scratch {
  Kernel kernel;
  EnvelopeScratch along_y, along_z;
  Scratch(const VoxelGrid& grid)
      : kernel(pick_kernel(grid)), along_y(grid.dims().y()), along_z(grid.dims().z()) {}
};

Passes::Passes(const VoxelGrid& grid) : grid_(grid) {
  check_dims(grid_);
  scratch_ = std::make_unique<Scratch>(grid_);
}

Passes::~Passes() = default;

void Passes::slab(int k, std::int32_t* slab) const {
  const int nx = grid_.dims().x(), ny = grid_.dims().y();
  const std::uint8_t* occ = grid_.data().data() + std::ptrdiff_t(k) * nx * ny;
  for (int j = 0; j < ny; ++j) row_pass(occ + std::ptrdiff_t(j) * nx, slab + std::ptrdiff_t(j) * nx, nx);
  if (ny > 1) envelope_columns(slab, nx, nx, ny, {false, false}, scratch_->kernel, scratch_->along_y);
}

void Passes::columns(std::int32_t* field, int j, int x0, int width) const {
  const int nx = grid_.dims().x(), ny = grid_.dims().y(), nz = grid_.dims().z();
  const std::ptrdiff_t plane = std::ptrdiff_t(nx) * ny;
  envelope_columns(field + std::ptrdiff_t(j) * nx + x0, width, plane, nz, {grid_.floor_occupied(), true},
                   scratch_->kernel, scratch_->along_z);
}

}  // namespace vsnet::edt

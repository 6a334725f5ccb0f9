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
  const auto n = static_cast<std::size_t>(size());
  occupancy_.resize(n);  // uninitialised (the allocator's construct)
  if (!Occupancy::allocator_type::allocates_zeroed(n)) std::fill(occupancy_.begin(), occupancy_.end(), 0);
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
// the lockstep kernels (AVX-512 and AVX2): one scan (edt_lockstep_scan.h)
// over each instruction set's lanes, compiled for that set and picked at run
// time by pick_kernel()
#define VSNET_EDT_SIMD_KERNELS 1
// GCC takes a target pragma; clang (the fuzz build) an attribute on every
// function of the region
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx512f")
#endif
namespace avx512 {

// 16 lanes a tile, lane masks in k-registers
constexpr int kWidth = kLanes;
using I = __m512i;
using M = __mmask16;
inline I set1(int x) { return _mm512_set1_epi32(x); }
inline I zero() { return _mm512_setzero_si512(); }
inline I add(I a, I b) { return _mm512_add_epi32(a, b); }
inline I sub(I a, I b) { return _mm512_sub_epi32(a, b); }
inline I mul(I a, I b) { return _mm512_mullo_epi32(a, b); }
inline I bit_or(I a, I b) { return _mm512_or_si512(a, b); }
template <int N>
inline I shl(I a) { return _mm512_slli_epi32(a, N); }
inline M gt(I a, I b) { return _mm512_cmpgt_epi32_mask(a, b); }
inline M both(M a, M b) { return a & b; }
inline M either(M a, M b) { return a | b; }
inline M no_lanes() { return 0; }
inline bool any(M m) { return m != 0; }
inline I select(M m, I if_true, I if_false) { return _mm512_mask_mov_epi32(if_false, m, if_true); }
inline I keep(M m, I v) { return _mm512_maskz_mov_epi32(m, v); }
inline I load(const std::int32_t* p, M lanes, I fill) { return _mm512_mask_loadu_epi32(fill, lanes, p); }
inline void store(std::int32_t* p, M lanes, I v) { _mm512_mask_storeu_epi32(p, lanes, v); }

// floor(num / den) by a float division corrected to the exact floor
inline I floor_div(I num, I den) {
  const I one = set1(1);
  I w = _mm512_cvttps_epi32(_mm512_div_ps(_mm512_cvtepi32_ps(num), _mm512_cvtepi32_ps(den)));
  w = _mm512_mask_sub_epi32(w, _mm512_cmpgt_epi32_mask(mul(w, den), num), w, one);
  return _mm512_mask_add_epi32(w, _mm512_cmple_epi32_mask(mul(add(w, one), den), num), w, one);
}

// Lanes in m step down their stacks: the record at the row of the current
// apex holds the parabola under it. One 64-bit record per lane halves the
// gathered elements against separate link and height arrays (the gathers
// are what this scan spends its time on).
inline void pop_lanes(I& s, I& f, I& t, M m, const std::int64_t* rec) {
  const I lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const I at = add(shl<4>(add(s, set1(1))), lane);
  const I r0 = _mm512_mask_i32gather_epi64(zero(), __mmask8(m), _mm512_castsi512_si256(at), rec, 8);
  const I r1 = _mm512_mask_i32gather_epi64(zero(), __mmask8(m >> 8), _mm512_extracti64x4_epi64(at, 1), rec, 8);
  // dwords of r0, r1: link, height of lanes 0-7, then of lanes 8-15
  const I even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const I l = _mm512_permutex2var_epi32(r0, even, r1);
  f = _mm512_mask_mov_epi32(f, m, _mm512_permutex2var_epi32(r0, add(even, set1(1)), r1));
  s = _mm512_mask_sub_epi32(s, m, _mm512_srli_epi32(l, 16), set1(2));
  t = _mm512_mask_and_epi32(t, m, l, set1(0xFFFF));
}

// Stores the records of 16 lanes (link, height) at rec.
inline void store_records(std::int64_t* rec, I link, I height) {
  const I lo = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const I hi = add(lo, set1(8));
  _mm512_storeu_si512(rec, _mm512_permutex2var_epi32(link, lo, height));
  _mm512_storeu_si512(rec + 8, _mm512_permutex2var_epi32(link, hi, height));
}

#include "vsnet/world/edt_lockstep_scan.h"

}  // namespace avx512
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace avx2 {

// For CPUs without AVX-512: 8 lanes a tile, lane masks as vectors (all ones
// or zero per lane); measured at 256^3 on one thread (VSNET_EDT_KERNEL=avx2
// on this Zen 4): 1 tile 126 ms, 2 tiles 75, 3 tiles 63, 4 tiles 56, 6 tiles
// 67, 8 tiles 63
constexpr int kWidth = 8;
constexpr int kTiles = 4;
using I = __m256i;
using M = __m256i;
inline I set1(int x) { return _mm256_set1_epi32(x); }
inline I zero() { return _mm256_setzero_si256(); }
inline I add(I a, I b) { return _mm256_add_epi32(a, b); }
inline I sub(I a, I b) { return _mm256_sub_epi32(a, b); }
inline I mul(I a, I b) { return _mm256_mullo_epi32(a, b); }
inline I bit_or(I a, I b) { return _mm256_or_si256(a, b); }
template <int N>
inline I shl(I a) { return _mm256_slli_epi32(a, N); }
inline M gt(I a, I b) { return _mm256_cmpgt_epi32(a, b); }
inline M both(M a, M b) { return _mm256_and_si256(a, b); }
inline M either(M a, M b) { return _mm256_or_si256(a, b); }
inline M no_lanes() { return _mm256_setzero_si256(); }
inline bool any(M m) { return !_mm256_testz_si256(m, m); }
inline I select(M m, I if_true, I if_false) { return _mm256_blendv_epi8(if_false, if_true, m); }
inline I keep(M m, I v) { return _mm256_and_si256(v, m); }
inline I load(const std::int32_t* p, M lanes, I fill) {
  return _mm256_blendv_epi8(fill, _mm256_maskload_epi32(p, lanes), lanes);
}
inline void store(std::int32_t* p, M lanes, I v) { _mm256_maskstore_epi32(p, lanes, v); }

// the exact floor of the float quotient: a comparison is -1 where true
inline I floor_div(I num, I den) {
  I w = _mm256_cvttps_epi32(_mm256_div_ps(_mm256_cvtepi32_ps(num), _mm256_cvtepi32_ps(den)));
  w = add(w, gt(mul(w, den), num));
  return sub(w, _mm256_andnot_si256(gt(mul(add(w, set1(1)), den), num), set1(-1)));
}

// as avx512::pop_lanes, 8 lanes
inline void pop_lanes(I& s, I& f, I& t, M m, const std::int64_t* rec) {
  const I lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const I at = add(shl<3>(add(s, set1(1))), lane);
  const auto base = reinterpret_cast<const long long*>(rec);
  const I r0 = _mm256_mask_i32gather_epi64(zero(), base, _mm256_castsi256_si128(at),
                                           _mm256_cvtepi32_epi64(_mm256_castsi256_si128(m)), 8);
  const I r1 = _mm256_mask_i32gather_epi64(zero(), base, _mm256_extracti128_si256(at, 1),
                                           _mm256_cvtepi32_epi64(_mm256_extracti128_si256(m, 1)), 8);
  // [l0 f0 .. l3 f3], [l4 f4 .. l7 f7] -> links and heights of lanes 0-7
  const I split = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const I p0 = _mm256_permutevar8x32_epi32(r0, split), p1 = _mm256_permutevar8x32_epi32(r1, split);
  const I l = _mm256_permute2x128_si256(p0, p1, 0x20);
  f = select(m, _mm256_permute2x128_si256(p0, p1, 0x31), f);
  s = select(m, sub(_mm256_srli_epi32(l, 16), set1(2)), s);
  t = select(m, _mm256_and_si256(l, set1(0xFFFF)), t);
}

// Stores the records of 8 lanes (link, height) at rec.
inline void store_records(std::int64_t* rec, I link, I height) {
  const I lo = _mm256_unpacklo_epi32(link, height), hi = _mm256_unpackhi_epi32(link, height);
  _mm256_storeu_si256(reinterpret_cast<I*>(rec), _mm256_permute2x128_si256(lo, hi, 0x20));
  _mm256_storeu_si256(reinterpret_cast<I*>(rec + 4), _mm256_permute2x128_si256(lo, hi, 0x31));
}

#include "vsnet/world/edt_lockstep_scan.h"

}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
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
        case 1: avx512::envelope_tiles<1>(col, mask, stride, n, kind, rec); break;
        case 2: avx512::envelope_tiles<2>(col, mask, stride, n, kind, rec); break;
        case 3: avx512::envelope_tiles<3>(col, mask, stride, n, kind, rec); break;
        default: avx512::envelope_tiles<4>(col, mask, stride, n, kind, rec); break;
      }
    }
    return;
  }
  if (kernel == Kernel::Avx2) {
    constexpr int kGroup = avx2::kTiles * avx2::kWidth;
    for (int x0 = 0; x0 < nx; x0 += kGroup) {
      std::int32_t* col[avx2::kTiles];
      alignas(32) std::int32_t lanes[avx2::kTiles][avx2::kWidth];
      __m256i mask[avx2::kTiles];
      for (int k = 0; k < avx2::kTiles; ++k) {
        const int left = nx - (x0 + k * avx2::kWidth);
        col[k] = left > 0 ? first + x0 + k * avx2::kWidth : first;
        for (int L = 0; L < avx2::kWidth; ++L) lanes[k][L] = L < left ? -1 : 0;
        std::memcpy(&mask[k], lanes[k], sizeof(mask[k]));
      }
      avx2::envelope_tiles<avx2::kTiles>(col, mask, stride, n, kind, scratch.rec.data());
    }
    return;
  }
#endif
  (void)kernel;
  for (int x0 = 0; x0 < nx; x0 += kLanes)
    envelope_block(first, x0, std::min(kLanes, nx - x0), stride, n, kind, scratch.lines.data(), scratch.env);
}

// The squared 2-D EDT of one z-slab (nx * ny voxels at occ, out): the x pass
// of its rows, then the envelope along y. A slab without an occupied voxel
// is "none" throughout after the x pass and its envelope leaves it so: one
// fill instead (a third of the slabs of a table-top cell, above the
// obstacles).
void slab_pass(const std::uint8_t* occ, std::int32_t* out, int nx, int ny, Kernel kernel,
               EnvelopeScratch& scratch) {
  int j0 = 0;  // the first row with an occupied voxel
  while (j0 < ny && next_occupied(occ + std::ptrdiff_t(j0) * nx, 0, nx) == nx) ++j0;
  if (j0 == ny) {
    std::fill(out, out + std::ptrdiff_t(nx) * ny, kNone);
    return;
  }
  for (int j = 0; j < ny; ++j) row_pass(occ + std::ptrdiff_t(j) * nx, out + std::ptrdiff_t(j) * nx, nx);
  if (ny > 1) envelope_columns(out, nx, nx, ny, {false, false}, kernel, scratch);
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
  // x then y, one z-slab at a time: the slab's squared distances (nx * ny
  // values, 40 kB at 100 x 100) are still in the core's cache when the y
  // envelope reads them back (at 650k voxels, whose 2.6 MB mostly stay in
  // L3 anyway, this alone measured no faster; it keeps the field's traffic
  // to the z pass on larger grids)
  split(nz, threads, [&](int begin, int end) {
    EnvelopeScratch scratch(ny);
    for (int k = begin; k < end; ++k) slab_pass(occ + k * plane, g + k * plane, nx, ny, kernel, scratch);
  });
  // z, with the floor: the nx * ny columns start at the first slab's
  // consecutive values, so they run as one row of columns, in groups of 64
  // across the ends of y-rows (at 100 x 100, 157 groups of 4 tiles where
  // 100 rows of 64 + 36 columns took 200 groups, 700 tiles)
  const int columns = nx * ny;  // below 2^30: check_dims bounds nx^2 + ny^2
  constexpr int kGroup = kTiles * kLanes;
  const int groups = (columns + kGroup - 1) / kGroup;
  split(groups, threads, [&](int begin, int end) {
    EnvelopeScratch scratch(nz);
    const int c0 = begin * kGroup, c1 = std::min(columns, end * kGroup);
    envelope_columns(g + c0, c1 - c0, plane, nz, {grid_.floor_occupied(), true}, kernel, scratch);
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
  slab_pass(grid_.data().data() + std::ptrdiff_t(k) * nx * ny, slab, nx, ny, scratch_->kernel, scratch_->along_y);
}

void Passes::columns(std::int32_t* field, int j, int x0, int width) const {
  const int nx = grid_.dims().x(), ny = grid_.dims().y(), nz = grid_.dims().z();
  const std::ptrdiff_t plane = std::ptrdiff_t(nx) * ny;
  envelope_columns(field + std::ptrdiff_t(j) * nx + x0, width, plane, nz, {grid_.floor_occupied(), true},
                   scratch_->kernel, scratch_->along_z);
}

}  // namespace vsnet::edt

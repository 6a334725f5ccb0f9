#include "vsnet/world/distance_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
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
// Three separable passes: along z a two-sweep scan of 1-D distances (plane by
// plane, contiguous), then per z-slab (in cache) the lower envelope along y
// and along x. The envelope passes first try a vectorised bounded search:
// out(u) = min over offsets o of f(u +- o) + o^2, for 16 adjacent outputs in
// lockstep (16 x-columns for y, 16 consecutive voxels for x), stopping at the
// first o with o^2 >= every current minimum (no farther offset can be lower,
// so the result is exact). It costs O(distance) per voxel but is branch-free
// and contiguous, so it beats the O(1) Meijster scan (which is branchy) up to
// distances of several dozen voxels; past kCap the tile (16 y-columns) or the
// group of 16 x-rows is redone by a 16-lane lockstep Meijster scan
// (envelope_tile_avx512, O(n) whatever the distances), or without AVX-512 by
// the scalar one.

namespace {

constexpr std::int32_t kFar = DistanceField::kFar;
// "no obstacle" inside the passes, both for the 1-D linear distances of the
// first pass and the squared ones after it: every real squared distance is
// below it (check_dims) and kNone + o^2 still fits in 31 bits
constexpr std::int32_t kNone = 1 << 30;
constexpr int kLanes = 16;
// the bounded search gives up past this offset (and that tile or line takes
// the Meijster scan); the break-even against it is well above
constexpr int kCap = 96;
// padding of the x-lines for the bounded search (offsets up to kCap + 4)
constexpr int kPad = kCap + 4;

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(VSNET_EDT_NO_CLONES)
// one clone per ISA, picked at load time (the build targets baseline x86-64)
#define VSNET_EDT_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
// lowered to SSE2 the search is several times slower than the Meijster scan:
// only with AVX2 or better
bool use_search() { return __builtin_cpu_supports("avx2"); }
#else
#define VSNET_EDT_CLONES
bool use_search() { return false; }
#endif

// Scratch for the 1-D lower envelope of parabolas of one line.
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

void check_dims(const VoxelGrid& grid) {
  const Eigen::Vector3i& d = grid.dims();
  // the floor layer sits one voxel below k = 0: distances up to nz along z
  const std::int64_t dz = grid.floor_occupied() ? d.z() : d.z() - 1;
  const std::int64_t worst = std::int64_t(d.x() - 1) * (d.x() - 1) +
                             std::int64_t(d.y() - 1) * (d.y() - 1) + dz * dz;
  // also leaves room for u * u + f in envelope_line and kNone + o^2
  if (worst >= (std::int64_t(1) << 30))
    throw std::invalid_argument("DistanceField: grid of " + std::to_string(d.x()) + " x " +
                                std::to_string(d.y()) + " x " + std::to_string(d.z()) +
                                " voxels is too long for 32-bit squared distances");
}

// Phase 1 over the columns xy in [begin, end): g = distance along z to the
// nearest occupied voxel, then squared (kNone for a column without any).
// Plane by plane, so the inner loops are contiguous and vectorise.
void column_pass(const VoxelGrid& grid, std::int32_t* g, std::int64_t begin, std::int64_t end) {
  const Eigen::Vector3i& d = grid.dims();
  const std::int64_t plane = std::int64_t(d.x()) * d.y();
  const std::uint8_t* occ = grid.data().data();
  // forward: from below (the floor layer, when occupied, is at k = -1)
  {
    const std::int32_t first_free = grid.floor_occupied() ? 1 : kNone;
    const std::uint8_t* o = occ;
    std::int32_t* out = g;
    for (std::int64_t xy = begin; xy < end; ++xy) out[xy] = o[xy] ? 0 : first_free;
  }
  for (int k = 1; k < d.z(); ++k) {
    const std::uint8_t* o = occ + k * plane;
    const std::int32_t* prev = g + (k - 1) * plane;
    std::int32_t* out = g + k * plane;
    for (std::int64_t xy = begin; xy < end; ++xy) {
      const std::int32_t up = std::min(prev[xy] + 1, kNone);
      out[xy] = o[xy] ? 0 : up;
    }
  }
  // backward: from above, squaring each plane as it becomes final; `run`
  // carries the linear distance of the plane above
  std::vector<std::int32_t> run_buffer(static_cast<std::size_t>(end - begin));
  std::int32_t* run = run_buffer.data() - begin;
  for (int k = d.z() - 1; k >= 0; --k) {
    std::int32_t* out = g + k * plane;
    if (k == d.z() - 1) {
      for (std::int64_t xy = begin; xy < end; ++xy) run[xy] = out[xy];
    } else {
      for (std::int64_t xy = begin; xy < end; ++xy) run[xy] = std::min(out[xy], run[xy] + 1);
    }
    for (std::int64_t xy = begin; xy < end; ++xy) {
      const std::int32_t v = run[xy];
      out[xy] = v >= kNone ? kNone : v * v;
    }
  }
}

// 16 lanes of int32 (GCC vector extensions: one zmm, two ymm or four xmm).
// The helpers are always inlined into the clones, so the warning about the
// ABI of a 64-byte vector return without AVX-512 does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef std::int32_t Vec __attribute__((vector_size(4 * kLanes)));
typedef std::int32_t VecU __attribute__((vector_size(4 * kLanes), aligned(4)));
typedef std::int64_t Vec64 __attribute__((vector_size(4 * kLanes)));
typedef double VecD __attribute__((vector_size(8 * kLanes)));

[[gnu::always_inline]] inline Vec load(const std::int32_t* p) { return *reinterpret_cast<const VecU*>(p); }
[[gnu::always_inline]] inline void store(std::int32_t* p, Vec v) { *reinterpret_cast<VecU*>(p) = v; }
[[gnu::always_inline]] inline Vec vmin(Vec a, Vec b) { return a < b ? a : b; }
[[gnu::always_inline]] inline bool any(Vec m) {
  const Vec64 q = reinterpret_cast<Vec64>(m);
  return ((q[0] | q[1]) | (q[2] | q[3])) | ((q[4] | q[5]) | (q[6] | q[7]));
}

// The bounded search along y for the 16 columns x0 .. x0 + 15 of a slab
// (`in` and `out` point at column x0 of row 0; rows `stride` apart, n rows).
// Returns false, leaving `out` partly written, when some voxel needs an
// offset beyond kCap. Lanes whose line has no finite value stay kNone.
VSNET_EDT_CLONES
bool tile_search(const std::int32_t* in, std::int32_t* out, std::ptrdiff_t stride, int n) {
  // lanes with some finite value; the others never ask for more offsets
  Vec live = load(in);
  for (int j = 1; j < n; ++j) live = vmin(live, load(in + j * stride));
  const Vec none = live >= kNone;  // -1 on a lane without any finite value
  if (!any(~none)) {
    for (int j = 0; j < n; ++j) store(out + j * stride, live);
    return true;
  }
  const Vec dead = none & kNone;  // subtracted: a dead lane never asks
  for (int j = 0; j < n; ++j) {
    const std::int32_t* r = in + j * stride;
    Vec best = load(r);
    // the test (a horizontal reduction) once per 4 offsets; more offsets
    // than needed change nothing
    for (int o = 1;; o += 4) {
      // offsets >= o cost >= o^2: done when every live lane is at most that
      if (!any((best - dead) > o * o)) break;
      if (j - o < 0 && j + o >= n) break;
      if (o > kCap) return false;
      if (j - o - 3 >= 0) {
        best = vmin(best, load(r - o * stride) + o * o);
        best = vmin(best, load(r - (o + 1) * stride) + (o + 1) * (o + 1));
        best = vmin(best, load(r - (o + 2) * stride) + (o + 2) * (o + 2));
        best = vmin(best, load(r - (o + 3) * stride) + (o + 3) * (o + 3));
      } else {
        for (int m = o; m < o + 4 && j - m >= 0; ++m) best = vmin(best, load(r - m * stride) + m * m);
      }
      if (j + o + 3 < n) {
        best = vmin(best, load(r + o * stride) + o * o);
        best = vmin(best, load(r + (o + 1) * stride) + (o + 1) * (o + 1));
        best = vmin(best, load(r + (o + 2) * stride) + (o + 2) * (o + 2));
        best = vmin(best, load(r + (o + 3) * stride) + (o + 3) * (o + 3));
      } else {
        for (int m = o; m < o + 4 && j + m < n; ++m) best = vmin(best, load(r + m * stride) + m * m);
      }
    }
    store(out + j * stride, best);
  }
  return true;
}

// The bounded search along a contiguous line of n >= kLanes values, 16
// consecutive outputs at a time. `p` is the line with kPad values of
// kNone on either side (p[-kPad] .. p[n + kPad - 1] readable); `out` gets the
// result with kNone as kFar. The line has a finite value. Returns false when
// some voxel needs an offset beyond kCap.
VSNET_EDT_CLONES
bool line_search(const std::int32_t* p, std::int32_t* out, int n) {
  for (int i0 = 0;; i0 += kLanes) {
    if (i0 > n - kLanes) i0 = n - kLanes;  // the last group overlaps the one before
    const std::int32_t* r = p + i0;
    Vec best = load(r);
    const int reach = std::max(i0 + kLanes - 1, n - 1 - i0);  // beyond it: only padding
    for (int o = 1;; o += 4) {
      if (!any(best > o * o) || o > reach) break;
      if (o > kCap) return false;
      for (int m = o; m < o + 4; ++m) best = vmin(best, vmin(load(r - m), load(r + m)) + m * m);
    }
    store(out + i0, best >= kNone ? Vec{} + kFar : best);
    if (i0 == n - kLanes) return true;
  }
}

// Meijster's second phase on 16 lines at once, in lockstep: lane L is the
// line in[L + u * stride], u = 0 .. n - 1, and its result goes to
// out[L + u * stride] (out != in; kNone stays kNone). The cost is O(n) per
// line whatever the distances, the loads and stores of row u are contiguous
// 16-wide, and each lane keeps its own stack of parabolas.
//
// The stack is a linked list stored by apex row, so that a push (all lanes
// push the row they are at) is a plain vector store: t[u * 16 + L] holds the
// apex below apex u on lane L's stack (-1 at the bottom) and the first index
// where that one is lowest. The top of every stack (apex s, height f, start
// t) is in registers; only a pop reads memory per lane (two gathers).
// Exact: the pop test is Meijster's integer comparison, and the start of a
// new region floor(num / (2 (u - s))) + 1 is computed in double, where
// num < 2^31 and the divisor < 2^16 make the rounded quotient floor
// correctly (an integer quotient is exact, otherwise it is >= 1 / divisor
// below the next integer, far more than the rounding error).
#if defined(__GNUC__) && defined(__x86_64__)
#define VSNET_EDT_AVX512 1
// (AVX-512: the per-lane pops are masked gathers; written with GCC vector
// extensions instead, the pops go lane by lane through memory and the whole
// is slower than the scalar scan.)
__attribute__((target("avx512f"))) void envelope_tile_avx512(const std::int32_t* in, std::int32_t* out,
                                                             std::ptrdiff_t stride, int n,
                                                             std::int32_t* prev, std::int32_t* t) {
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  // row offsets of lane L: r * stride + L in `in`, r * 16 + L in prev and t
  // (int32 indices: a slab of 2^31 voxels would be 8 GB)
  const __m512i vstride = _mm512_set1_epi32(static_cast<std::int32_t>(stride));
  const __m512i none = _mm512_set1_epi32(kNone), zero = _mm512_setzero_si512();
  const __m512i one = _mm512_set1_epi32(1), low = _mm512_set1_epi32(0xFFFF);
  (void)prev;  // the AVX-512 version keeps its links in t
  // pops: lanes in m step down their stacks. Row s of `t` here holds the
  // link below apex s packed as (prev + 1) << 16 | t(prev) (both < 2^15,
  // check_dims), so a pop is one gather of the link and one of f(prev).
#define VSNET_EDT_POP(m)                                                                               \
  do {                                                                                                 \
    const __m512i link = _mm512_mask_i32gather_epi32(zero, m, _mm512_add_epi32(_mm512_slli_epi32(ts, 4), lane), t, 4); \
    ts = _mm512_mask_mov_epi32(ts, m, _mm512_sub_epi32(_mm512_srli_epi32(link, 16), one));          \
    tt = _mm512_mask_mov_epi32(tt, m, _mm512_and_si512(link, low));                                 \
    const __mmask16 h = _mm512_mask_cmpge_epi32_mask(m, ts, zero);                                      \
    tf = _mm512_mask_i32gather_epi32(tf, h, _mm512_add_epi32(_mm512_mullo_epi32(ts, vstride), lane), in, 4); \
  } while (0)

  __m512i ts = _mm512_set1_epi32(-1), tf = none, tt = zero;
  for (int u = 0; u < n; ++u) {
    const __m512i fu = _mm512_loadu_si512(in + u * stride);
    const __mmask16 valid = _mm512_cmplt_epi32_mask(fu, none);
    if (!valid) continue;
    const __m512i vu = _mm512_set1_epi32(u);
    __mmask16 has;
    for (;;) {
      has = _mm512_cmpge_epi32_mask(ts, zero);
      const __m512i a = _mm512_sub_epi32(tt, ts), b = _mm512_sub_epi32(tt, vu);
      const __m512i above = _mm512_add_epi32(_mm512_mullo_epi32(a, a), tf);
      const __m512i below = _mm512_add_epi32(_mm512_mullo_epi32(b, b), fu);
      const __mmask16 drop = _mm512_mask_cmpgt_epi32_mask(valid & has, above, below);
      if (!drop) break;
      VSNET_EDT_POP(drop);
    }
    const __mmask16 hv = has & valid;
    const __m512i num = _mm512_maskz_sub_epi32(
        hv, _mm512_add_epi32(_mm512_sub_epi32(_mm512_set1_epi32(u * u), _mm512_mullo_epi32(ts, ts)), fu), tf);
    const __m512i den = _mm512_mask_slli_epi32(_mm512_set1_epi32(1), hv, _mm512_sub_epi32(vu, ts), 1);
    const __m512d qlo = _mm512_div_pd(_mm512_cvtepi32_pd(_mm512_castsi512_si256(num)),
                                      _mm512_cvtepi32_pd(_mm512_castsi512_si256(den)));
    const __m512d qhi = _mm512_div_pd(_mm512_cvtepi32_pd(_mm512_extracti64x4_epi64(num, 1)),
                                      _mm512_cvtepi32_pd(_mm512_extracti64x4_epi64(den, 1)));
    __m512i w = _mm512_inserti64x4(_mm512_castsi256_si512(_mm512_cvttpd_epi32(qlo)), _mm512_cvttpd_epi32(qhi), 1);
    w = _mm512_maskz_add_epi32(hv, w, _mm512_set1_epi32(1));
    const __mmask16 push = _mm512_mask_cmplt_epi32_mask(valid, w, _mm512_set1_epi32(n));
    _mm512_storeu_si512(t + u * kLanes, _mm512_or_si512(_mm512_slli_epi32(_mm512_add_epi32(ts, one), 16), tt));
    ts = _mm512_mask_mov_epi32(ts, push, vu);
    tf = _mm512_mask_mov_epi32(tf, push, fu);
    tt = _mm512_mask_mov_epi32(tt, push, w);
  }
  for (int u = n - 1; u >= 0; --u) {
    const __m512i vu = _mm512_set1_epi32(u);
    for (;;) {
      const __mmask16 drop = _mm512_mask_cmplt_epi32_mask(_mm512_cmpge_epi32_mask(ts, zero), vu, tt);
      if (!drop) break;
      VSNET_EDT_POP(drop);
    }
    const __m512i d = _mm512_sub_epi32(vu, ts);
    const __m512i v = _mm512_add_epi32(_mm512_mullo_epi32(d, d), tf);
    _mm512_storeu_si512(out + u * stride, _mm512_mask_mov_epi32(none, _mm512_cmpge_epi32_mask(ts, zero), v));
  }
#undef VSNET_EDT_POP
}
#endif

// The same result without AVX-512: each of the 16 lines through the scalar
// scan (`prev` is scratch for one line).
void envelope_tile_scalar(const std::int32_t* in, std::int32_t* out, std::ptrdiff_t stride, int n,
                          std::int32_t* prev, Envelope& e) {
  for (int L = 0; L < kLanes; ++L) {
    for (int u = 0; u < n; ++u) prev[u] = in[u * stride + L];
    envelope_line(prev, n, e);
    for (int u = 0; u < n; ++u) out[u * stride + L] = prev[u];
  }
}

// envelope_tile_avx512 when the CPU has it, else the scalar scan.
void envelope_tile_best(const std::int32_t* in, std::int32_t* out, std::ptrdiff_t stride, int n,
                        std::int32_t* prev, std::int32_t* t, Envelope& e) {
#ifdef VSNET_EDT_AVX512
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return envelope_tile_avx512(in, out, stride, n, prev, t);
#endif
  (void)t;
  envelope_tile_scalar(in, out, stride, n, prev, e);
}

// Per-thread scratch of the slab passes.
struct SlabScratch {
  Envelope env;
  std::vector<std::int32_t> slab;  // the slab after the y pass
  std::vector<std::int32_t> tile;  // kLanes y-lines, contiguous, for the fallback
  std::vector<std::int32_t> pad;   // one x-line with kPad of kNone on each side
  std::vector<std::int32_t> a, b;  // kLanes x-lines, interleaved (x pass fallback)
  std::vector<std::int32_t> prev, t;  // the stacks of envelope_tile_avx512
  SlabScratch(int nx, int ny)
      : env(std::max(nx, ny)),
        slab(std::size_t(nx) * ny),
        tile(std::size_t(kLanes) * ny),
        pad(std::size_t(nx) + 2 * kPad, kNone),
        a(std::size_t(kLanes) * nx),
        b(std::size_t(kLanes) * nx),
        prev(std::size_t(kLanes) * std::max(nx, ny)),
        t(std::size_t(kLanes) * std::max(nx, ny)) {}
};

// Meijster along y for the w columns x0 .. x0 + w - 1 of `in`, into `out`:
// gathered into contiguous lines, solved, scattered back.
void tile_envelope(const std::int32_t* in, std::int32_t* out, int nx, int ny, int x0, int w,
                   SlabScratch& s) {
  std::int32_t* tile = s.tile.data();
  for (int j = 0; j < ny; ++j) {
    const std::int32_t* row = in + std::int64_t(j) * nx + x0;
    for (int c = 0; c < w; ++c) tile[std::size_t(c) * ny + j] = row[c];
  }
  for (int c = 0; c < w; ++c) envelope_line(tile + std::size_t(c) * ny, ny, s.env);
  for (int j = 0; j < ny; ++j) {
    std::int32_t* row = out + std::int64_t(j) * nx + x0;
    for (int c = 0; c < w; ++c) row[c] = tile[std::size_t(c) * ny + j];
  }
}

// Phases 2 and 3 on the z-slabs [k_begin, k_end): along y into the scratch
// slab, then along x back into g (where kNone becomes kFar).
void slab_pass(const VoxelGrid& grid, std::int32_t* g, int k_begin, int k_end) {
  const Eigen::Vector3i& d = grid.dims();
  const int nx = d.x(), ny = d.y();
  const std::int64_t plane = std::int64_t(nx) * ny;
  SlabScratch s(nx, ny);
  std::int32_t* mid = s.slab.data();
  std::int32_t* pad = s.pad.data() + kPad;
  const bool search = use_search();
  for (int k = k_begin; k < k_end; ++k) {
    std::int32_t* slab = g + k * plane;
    // along y
    if (ny == 1) {
      std::copy(slab, slab + plane, mid);
    } else if (nx < kLanes || !search) {
      for (int x0 = 0; x0 < nx; x0 += kLanes) tile_envelope(slab, mid, nx, ny, x0, std::min(kLanes, nx - x0), s);
    } else {
      for (int x0 = 0;; x0 += kLanes) {
        if (x0 > nx - kLanes) x0 = nx - kLanes;  // overlapping last tile: same values again
        if (!tile_search(slab + x0, mid + x0, nx, ny))
          envelope_tile_best(slab + x0, mid + x0, nx, ny, s.prev.data(), s.t.data(), s.env);
        if (x0 == nx - kLanes) break;
      }
    }
    // along x: the bounded search row by row; a group of 16 rows where it
    // gives up on some row is redone by envelope_tile_best, transposed
    if (ny < kLanes || nx < kLanes || !search) {
      for (int j = 0; j < ny; ++j) {
        const std::int32_t* src = mid + std::int64_t(j) * nx;
        std::int32_t* dst = slab + std::int64_t(j) * nx;
        std::copy(src, src + nx, dst);
        envelope_line(dst, nx, s.env);
        for (int i = 0; i < nx; ++i) dst[i] = dst[i] >= kNone ? kFar : dst[i];
      }
      continue;
    }
    std::int32_t *a = s.a.data(), *b = s.b.data();
    for (int j0 = 0;; j0 += kLanes) {
      if (j0 > ny - kLanes) j0 = ny - kLanes;  // overlapping last group: same values again
      const std::int32_t* src = mid + std::int64_t(j0) * nx;
      std::int32_t* dst = slab + std::int64_t(j0) * nx;
      bool done = true;
      for (int L = 0; L < kLanes && done; ++L) {
        const std::int32_t* row = src + std::int64_t(L) * nx;
        std::int32_t lowest = kNone;
        for (int i = 0; i < nx; ++i) lowest = std::min(lowest, row[i]);
        if (lowest >= kNone) {
          std::fill(dst + std::int64_t(L) * nx, dst + std::int64_t(L + 1) * nx, kFar);
          continue;
        }
        std::copy(row, row + nx, pad);
        done = line_search(pad, dst + std::int64_t(L) * nx, nx);
      }
      if (!done) {
        for (int L = 0; L < kLanes; ++L)
          for (int i = 0; i < nx; ++i) a[i * kLanes + L] = src[std::int64_t(L) * nx + i];
        envelope_tile_best(a, b, kLanes, nx, s.prev.data(), s.t.data(), s.env);
        for (int L = 0; L < kLanes; ++L)
          for (int i = 0; i < nx; ++i) {
            const std::int32_t v = b[i * kLanes + L];
            dst[std::int64_t(L) * nx + i] = v >= kNone ? kFar : v;
          }
      }
      if (j0 == ny - kLanes) break;
    }
  }
}

}  // namespace

DistanceField::DistanceField(VoxelGrid grid) : DistanceField(std::move(grid), 1) {}

DistanceField::DistanceField(VoxelGrid grid, int threads) : grid_(std::move(grid)) {
  if (threads < 1) throw std::invalid_argument("DistanceField: threads must be >= 1");
  if (grid_.size() == 0) return;
  check_dims(grid_);
  sq_.resize(static_cast<std::size_t>(grid_.size()));
  std::int32_t* g = sq_.data();
  const Eigen::Vector3i& d = grid_.dims();
  const std::int64_t plane = std::int64_t(d.x()) * d.y();
  const int n_threads = static_cast<int>(std::min<std::int64_t>(threads, d.z()));

  if (n_threads <= 1) {
    column_pass(grid_, g, 0, plane);
    slab_pass(grid_, g, 0, d.z());
    return;
  }
  // columns split across threads (aligned to 16 ints so no two threads share
  // a cache line), then slabs split across threads
  std::vector<std::thread> pool;
  pool.reserve(n_threads);
  for (int t = 0; t < n_threads; ++t) {
    std::int64_t b = plane * t / n_threads, e = plane * (t + 1) / n_threads;
    b = t == 0 ? 0 : b & ~std::int64_t(15);
    e = t == n_threads - 1 ? plane : e & ~std::int64_t(15);
    pool.emplace_back([this, g, b, e] { column_pass(grid_, g, b, e); });
  }
  for (auto& th : pool) th.join();
  pool.clear();
  for (int t = 0; t < n_threads; ++t) {
    const int b = static_cast<int>(std::int64_t(d.z()) * t / n_threads);
    const int e = static_cast<int>(std::int64_t(d.z()) * (t + 1) / n_threads);
    pool.emplace_back([this, g, b, e] { slab_pass(grid_, g, b, e); });
  }
  for (auto& th : pool) th.join();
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

// The avx2 kernels: 4 doubles per instruction. Every standard header
// comes before the target pragma, so nothing of the standard library is
// compiled for avx2 here (see arm_kernels_impl.h).
#include <immintrin.h>

#include "vsnet/planning/arm_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace vsnet::planning {
namespace {

typedef double V __attribute__((vector_size(4 * sizeof(double))));
constexpr int kWidth = 4;
inline V splat(double x) { return V{} + x; }
inline V load(const double* p) { return (V)_mm256_loadu_pd(p); }
inline void store(double* p, V v) { _mm256_storeu_pd(p, (__m256d)v); }
inline V vsqrt(V x) { return (V)_mm256_sqrt_pd((__m256d)x); }
inline V vmin(V a, V b) { return a < b ? a : b; }
inline V vmax(V a, V b) { return a > b ? a : b; }
template <class Mask>
inline V vsel(Mask m, V a, V b) { return m ? a : b; }
template <class Mask>
inline bool all_of(Mask m) { return _mm256_movemask_pd((__m256d)m) == 0xF; }
template <class Mask>
inline bool any_of(Mask m) { return _mm256_movemask_pd((__m256d)m) != 0; }

#include "vsnet/planning/arm_kernels_impl.h"

}  // namespace

int rows_avx2(const CapsuleLanes& c, const ObstacleLanes& o, const BoundRequest& r, int first, double* out) {
  return rows_impl(c, o, r, first, out);
}

void sincos_avx2(const double* x, double* s, double* c) { sincos_impl(x, s, c); }

}  // namespace vsnet::planning

#pragma GCC pop_options
#else
namespace vsnet::planning {
int rows_avx2(const CapsuleLanes& c, const ObstacleLanes& o, const BoundRequest& r, int first, double* out) {
  return rows_scalar(c, o, r, first, out);
}
void sincos_avx2(const double* x, double* s, double* c) { sincos_scalar(x, s, c); }
}  // namespace vsnet::planning
#endif

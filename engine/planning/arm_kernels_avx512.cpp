// The avx512 kernels: 8 doubles per instruction. Every standard header
// comes before the target pragma, so nothing of the standard library is
// compiled for avx512 here (see arm_kernels_impl.h).
#include <immintrin.h>

#include "vsnet/planning/arm_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#pragma GCC push_options
#pragma GCC target("avx512f")

namespace vsnet::planning {
namespace {

typedef double V __attribute__((vector_size(8 * sizeof(double))));
constexpr int kWidth = 8;
inline V splat(double x) { return V{} + x; }
inline V load(const double* p) { return (V)_mm512_loadu_pd(p); }
inline void store(double* p, V v) { _mm512_storeu_pd(p, (__m512d)v); }
// the masked form: the plain one trips GCC 12 -Wmaybe-uninitialized on its undefined source
inline V vsqrt(V x) { return (V)_mm512_mask_sqrt_pd((__m512d)x, (__mmask8)0xFF, (__m512d)x); }
inline V vmin(V a, V b) { return a < b ? a : b; }
inline V vmax(V a, V b) { return a > b ? a : b; }
template <class Mask>
inline V vsel(Mask m, V a, V b) { return m ? a : b; }
template <class Mask>
inline bool all_of(Mask m) { return _mm512_cmpneq_epi64_mask((__m512i)m, _mm512_setzero_si512()) == 0xFF; }
template <class Mask>
inline bool any_of(Mask m) { return _mm512_cmpneq_epi64_mask((__m512i)m, _mm512_setzero_si512()) != 0; }

#include "vsnet/planning/arm_kernels_impl.h"

}  // namespace

int rows_avx512(const CapsuleLanes& c, const ObstacleLanes& o, const BoundRequest& r, int first, double* out) {
  return rows_impl(c, o, r, first, out);
}

void sincos_avx512(const double* x, double* s, double* c) { sincos_impl(x, s, c); }

}  // namespace vsnet::planning

#pragma GCC pop_options
#else
namespace vsnet::planning {
int rows_avx512(const CapsuleLanes& c, const ObstacleLanes& o, const BoundRequest& r, int first, double* out) {
  return rows_scalar(c, o, r, first, out);
}
void sincos_avx512(const double* x, double* s, double* c) { sincos_scalar(x, s, c); }
}  // namespace vsnet::planning
#endif

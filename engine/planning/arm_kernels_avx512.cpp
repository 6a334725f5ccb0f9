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

constexpr int kWidth = 8;
typedef double V __attribute__((vector_size(kWidth * sizeof(double))));
inline V splat(double x) { return V{} + x; }
// the masked form: the plain one trips GCC 12 -Wmaybe-uninitialized on its undefined source
inline V vsqrt(V x) { return (V)_mm512_mask_sqrt_pd((__m512d)x, (__mmask8)0xFF, (__m512d)x); }
// a mask is 8 lanes of all-ones or zero: compared with zero into a k-register
template <class Mask>
inline bool all_of(Mask m) { return _mm512_cmpneq_epi64_mask((__m512i)m, _mm512_setzero_si512()) == 0xFF; }
template <class Mask>
inline bool any_of(Mask m) { return _mm512_cmpneq_epi64_mask((__m512i)m, _mm512_setzero_si512()) != 0; }

#include "vsnet/planning/arm_kernels_impl.h"

}  // namespace

Kernels avx512_kernels() { return kernels_here("avx512"); }

}  // namespace vsnet::planning

#pragma GCC pop_options
#endif

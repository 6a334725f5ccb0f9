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

constexpr int kWidth = 4;
typedef double V __attribute__((vector_size(kWidth * sizeof(double))));
inline V splat(double x) { return V{} + x; }
inline V vsqrt(V x) { return (V)_mm256_sqrt_pd((__m256d)x); }
// a mask is 4 lanes of all-ones or zero: the sign bits say which
template <class Mask>
inline bool all_of(Mask m) { return _mm256_movemask_pd((__m256d)m) == 0xF; }
template <class Mask>
inline bool any_of(Mask m) { return _mm256_movemask_pd((__m256d)m) != 0; }

#include "vsnet/planning/arm_kernels_impl.h"

}  // namespace

Kernels avx2_kernels() { return kernels_here("avx2"); }

}  // namespace vsnet::planning

#pragma GCC pop_options
#endif

// The scalar kernels (one lane) and the run-time choice of kernels.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "vsnet/planning/arm_kernels.h"

namespace vsnet::planning {
namespace {

using V = double;
constexpr int kWidth = 1;
inline V splat(double x) { return x; }
inline V load(const double* p) { return *p; }
inline void store(double* p, V v) { *p = v; }
inline V vsqrt(V x) { return std::sqrt(x); }
inline V vmin(V a, V b) { return a < b ? a : b; }
inline V vmax(V a, V b) { return a > b ? a : b; }
inline V vsel(bool m, V a, V b) { return m ? a : b; }
inline bool all_of(bool m) { return m; }
inline bool any_of(bool m) { return m; }

#include "vsnet/planning/arm_kernels_impl.h"

}  // namespace

int rows_scalar(const CapsuleLanes& c, const ObstacleLanes& o, const BoundRequest& r, int first, double* out) {
  return rows_impl(c, o, r, first, out);
}

void sincos_scalar(const double* x, double* s, double* c) { sincos_impl(x, s, c); }

Kernels pick_kernels(std::string_view forced) {
  std::string want(forced);
  if (want.empty()) {
    const char* env = std::getenv("VSNET_ARM_KERNEL");
    if (env != nullptr) want = env;
  }
  const Kernels scalar{rows_scalar, sincos_scalar, "scalar", 1};
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (want == "scalar") return scalar;
  if (avx512 && want != "avx2") return {rows_avx512, sincos_avx512, "avx512", 8};
  if (avx2) return {rows_avx2, sincos_avx2, "avx2", 4};
#endif
  return scalar;
}

}  // namespace vsnet::planning

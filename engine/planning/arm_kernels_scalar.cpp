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
inline V vsqrt(V x) { return std::sqrt(x); }
inline bool all_of(bool m) { return m; }
inline bool any_of(bool m) { return m; }

#include "vsnet/planning/arm_kernels_impl.h"

}  // namespace

Kernels scalar_kernels() { return kernels_here("scalar"); }

Kernels pick_kernels(std::string_view forced) {
  std::string want(forced);
  if (want.empty()) {
    const char* env = std::getenv("VSNET_ARM_KERNEL");
    if (env != nullptr) want = env;
  }
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (want == "scalar") return scalar_kernels();
  if (avx512 && want != "avx2") return avx512_kernels();
  if (avx2) return avx2_kernels();
#endif
  return scalar_kernels();
}

}  // namespace vsnet::planning

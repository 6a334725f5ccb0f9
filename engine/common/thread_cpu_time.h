#pragma once
// The calling thread's CPU time, user and kernel (its page faults included):
// what a piece of work cost while the machine ran other work, where the wall
// clock also counts the time the thread waited for a CPU. Header-only, in
// common/ below every module: the run's timings, the trace's writer thread
// and the benchmarks read the same clock.

#include <ctime>

namespace vsnet {

/// [s] CPU time of the calling thread so far (0 if the clock is unavailable).
inline double thread_cpu_seconds() {
  timespec t{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace vsnet

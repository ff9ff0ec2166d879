#pragma once
/// @file
/// CPU time of the calling thread: what the front ends and filters report as their cost (wall
/// clock on a shared 2-vCPU machine says more about the neighbours than about the code).

#include <ctime>

namespace fednav {

/// Seconds of CPU time the calling thread has used.
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace fednav

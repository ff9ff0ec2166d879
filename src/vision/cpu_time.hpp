#pragma once
// CPU time of the calling thread, for FrameResult::seconds.

#include <ctime>

namespace fednav::vision::detail {

/// Seconds of CPU time the calling thread has used.
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace fednav::vision::detail

#pragma once
// Wall-clock timing for stats and benches: one clock, one conversion to milliseconds.
#include <chrono>

namespace rvx {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace rvx

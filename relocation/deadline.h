#pragma once
// Wall-clock budgets: when a call started at `start` with a budget of `ms` milliseconds must
// stop (0 or less: never). Capped at a year, so the sum cannot overflow the clock.
#include <algorithm>
#include <chrono>

namespace echoloc {

inline std::chrono::steady_clock::time_point deadline_after(std::chrono::steady_clock::time_point start, double ms) {
  if (!(ms > 0.0)) return std::chrono::steady_clock::time_point::max();
  const std::chrono::duration<double, std::milli> budget(std::min(ms, 3.6e6 * 24 * 365));
  return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(budget);
}

}  // namespace echoloc

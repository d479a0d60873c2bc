#pragma once
// Running statistics for loop timing: count, mean, max (no storage of samples).
#include <algorithm>
#include <cstdint>

namespace pal {

struct RunningStats {
  int64_t count = 0;
  double mean = 0.0;
  double max = 0.0;
  void add(double x) {
    ++count;
    mean += (x - mean) / static_cast<double>(count);
    max = count == 1 ? x : std::max(max, x);
  }
};

}  // namespace pal

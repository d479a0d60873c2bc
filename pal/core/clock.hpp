#pragma once
// Time as every process reads it. Wall time or sim time are chosen at start-up; code
// above pal never asks the operating system for the time.
#include <cstdint>

namespace pal {

class Clock {
 public:
  virtual ~Clock() = default;
  // Microseconds since the clock's epoch (process start for wall, sim start for sim).
  virtual int64_t now_us() const = 0;
  virtual bool is_sim() const = 0;
  double now_s() const { return static_cast<double>(now_us()) * 1e-6; }
};

// CLOCK_MONOTONIC in microseconds, the raw reading (not relative to any epoch).
int64_t monotonic_us();
// CLOCK_REALTIME in microseconds, for log and LCM message stamps only.
int64_t realtime_us();

}  // namespace pal

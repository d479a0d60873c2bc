#pragma once
// The wall clock: CLOCK_MONOTONIC relative to the process's start.
#include "pal/core/clock.hpp"

namespace pal {

class WallClock final : public Clock {
 public:
  WallClock();
  int64_t now_us() const override;
  bool is_sim() const override { return false; }
  // Sleeps until `deadline_us` on this clock (absolute, no drift accumulation).
  void sleep_until(int64_t deadline_us) const;

 private:
  int64_t epoch_us_;
};

}  // namespace pal

#pragma once
// Sim time: the clock the sim publishes on SIM_CLOCK, as seen by a participant.
#include <atomic>

#include "pal/core/clock.hpp"

namespace pal {

class SimClock final : public Clock {
 public:
  int64_t now_us() const override { return now_us_.load(std::memory_order_acquire); }
  bool is_sim() const override { return true; }
  void set(int64_t sim_utime) { now_us_.store(sim_utime, std::memory_order_release); }

 private:
  std::atomic<int64_t> now_us_{0};
};

}  // namespace pal

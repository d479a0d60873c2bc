#pragma once
// The sim's main loop: ticks of sim time, paced to the wall clock (real time or X times
// faster), or in lockstep with every registered participant as fast as they allow.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pal/simtime/lockstep.hpp"
#include "pal/unit/unit.hpp"

namespace sim_app {

struct ClockLoopOptions {
  double tick_hz = 100.0;          // lockstep tick = the robots' control period
  double duration_s = 0.0;         // 0 = until stopped
  bool lockstep = false;
  double rtf = 1.0;                // real-time factor outside lockstep; 0 = unpaced
  std::vector<std::string> participants;
  double start_timeout_s = 30.0;
};

struct ClockLoopResult {
  int64_t ticks = 0;
  double sim_s = 0.0;
  double wall_s = 0.0;
  std::vector<std::string> dropped;
  int64_t resends = 0;
  std::string late;                // who the resends waited for (LockstepCoordinator::late_summary)
};

class ClockLoop {
 public:
  // `step(tick, sim_utime)` advances the world by one tick before the tick is published.
  using StepFn = std::function<void(int64_t tick, int64_t sim_utime)>;
  ClockLoop(pal::Unit& unit, ClockLoopOptions opt);
  ClockLoopResult run(const StepFn& step);
  int64_t tick_us() const { return tick_us_; }
  int64_t resends() const { return coord_.resends(); }
  const pal::TaskStats& stats() const { return stats_; }

 private:
  pal::Unit& unit_;
  ClockLoopOptions opt_;
  int64_t tick_us_;
  pal::LockstepCoordinator coord_;
  pal::TaskStats stats_;
};

}  // namespace sim_app

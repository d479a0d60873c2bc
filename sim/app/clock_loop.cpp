#include "sim/app/clock_loop.hpp"

#include <cmath>
#include <thread>

#include <spdlog/spdlog.h>

#include "pal/core/clock.hpp"
#include "pal/core/error.hpp"

namespace sim_app {

ClockLoop::ClockLoop(pal::Unit& unit, ClockLoopOptions opt)
    : unit_(unit),
      opt_(std::move(opt)),
      tick_us_(static_cast<int64_t>(std::llround(1e6 / opt_.tick_hz))),
      coord_(unit.lcm(), {opt_.participants, 0.2, 10.0, opt_.start_timeout_s}) {
  if (opt_.rtf < 0) throw pal::Error("--rtf {}: must be positive (or 0 for unpaced)", opt_.rtf);
}

ClockLoopResult ClockLoop::run(const StepFn& step) {
  ClockLoopResult res;
  auto stop = [this] { return unit_.stopping(); };
  if (opt_.lockstep) {
    spdlog::info("lockstep: waiting for {} participant(s)", opt_.participants.size());
    if (!coord_.wait_for_participants([&] { unit_.service_health(); return stop(); })) return res;
  }
  const int64_t wall0 = pal::monotonic_us();
  const int64_t n_ticks = opt_.duration_s > 0 ? static_cast<int64_t>(std::llround(opt_.duration_s * opt_.tick_hz)) : -1;
  for (int64_t tick = 0; n_ticks < 0 || tick <= n_ticks; ++tick) {
    const int64_t sim_us = tick * tick_us_;
    const int64_t t0 = pal::monotonic_us();
    step(tick, sim_us);
    cleaning::sim_clock_t m;
    m.tick = tick;
    m.sim_utime = sim_us;
    m.tick_utime = tick_us_;
    m.wall_utime = pal::realtime_us();
    m.lockstep = opt_.lockstep;
    m.rtf = opt_.lockstep ? 0.0 : opt_.rtf;
    m.stopping = (tick == n_ticks) || stop();
    // Health while a tick waits for its acknowledgements, but not at every wake: the
    // check reads the wall clock, a system call in user-mode Linux.
    int wakes = 0;
    if (!coord_.tick(m, [&] {
          if (++wakes % 16 == 0) unit_.service_health();
          return false;
        }))
      break;
    res.ticks = tick + 1;
    res.sim_s = static_cast<double>(sim_us) * 1e-6;
    const int64_t took = pal::monotonic_us() - t0;
    ++stats_.runs;
    stats_.duration_us.add(static_cast<double>(took));
    if (!opt_.lockstep && opt_.rtf > 0) {
      // Pace to the wall clock: tick N is due at wall0 + N*tick/rtf.
      const int64_t due = wall0 + static_cast<int64_t>(static_cast<double>(sim_us + tick_us_) / opt_.rtf);
      const int64_t now = pal::monotonic_us();
      if (now > due + tick_us_) ++stats_.overruns;
      stats_.jitter_us.add(static_cast<double>(std::max<int64_t>(0, now - due)));
      if (due > now) std::this_thread::sleep_for(std::chrono::microseconds(due - now));
    }
    unit_.service_health();
    if (m.stopping) break;
  }
  res.wall_s = static_cast<double>(pal::monotonic_us() - wall0) * 1e-6;
  res.dropped = coord_.dropped();
  res.resends = coord_.resends();
  res.late = coord_.late_summary();
  return res;
}

}  // namespace sim_app

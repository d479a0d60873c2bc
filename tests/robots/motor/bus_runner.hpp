#pragma once
// A single-threaded event loop for the motor logic on real pal_can buses: frames are handed
// over the moment poll() says they are there, and `tick` runs every `period` of steady time.
// Test-side glue only; the drive_node/robot executables have their own (pal) loops.
#include <poll.h>

#include <chrono>
#include <functional>
#include <vector>

#include "pal/can/bus.hpp"
#include "robots/motor/canopen/time.hpp"

namespace motor::testing {

inline canopen::Time steady_now() {
  return std::chrono::duration_cast<canopen::Time>(std::chrono::steady_clock::now().time_since_epoch());
}

struct Endpoint {
  pal::can::Bus* bus;
  std::function<void(const pal::can::Frame&, canopen::Time)> on_frame;
};

// Runs for `duration` or until `done()` holds; returns whether `done()` held.
inline bool run_loop(const std::vector<Endpoint>& eps, canopen::Time period,
                     const std::function<void(canopen::Time)>& tick, canopen::Time duration,
                     const std::function<bool()>& done = [] { return false; }) {
  const canopen::Time end = steady_now() + duration;
  canopen::Time next = steady_now();
  std::vector<pollfd> fds;
  for (const auto& e : eps) fds.push_back({e.bus->fd(), POLLIN, 0});
  while (true) {
    canopen::Time now = steady_now();
    if (now >= next) {
      tick(now);
      next += period;
      if (next <= now) next = now + period;
      if (done()) return true;
    }
    if (now >= end) return false;
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count();
    for (auto& p : fds) p.revents = 0;
    ::poll(fds.data(), fds.size(), static_cast<int>(wait < 0 ? 0 : wait));
    for (size_t i = 0; i < eps.size(); ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      while (auto f = eps[i].bus->receive(std::chrono::nanoseconds(0))) eps[i].on_frame(*f, steady_now());
    }
    if (done()) return true;
  }
}

}  // namespace motor::testing

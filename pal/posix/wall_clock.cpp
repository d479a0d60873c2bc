#include "pal/posix/wall_clock.hpp"

#include <cerrno>
#include <ctime>

namespace pal {

WallClock::WallClock() : epoch_us_(monotonic_us()) {}

int64_t WallClock::now_us() const { return monotonic_us() - epoch_us_; }

void WallClock::sleep_until(int64_t deadline_us) const {
  const int64_t abs_us = deadline_us + epoch_us_;
  timespec ts{static_cast<time_t>(abs_us / 1000000), static_cast<long>((abs_us % 1000000) * 1000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace pal

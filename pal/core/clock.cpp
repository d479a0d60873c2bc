#include "pal/core/clock.hpp"

#include <ctime>

namespace pal {

static int64_t read(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

int64_t monotonic_us() { return read(CLOCK_MONOTONIC); }
int64_t realtime_us() { return read(CLOCK_REALTIME); }

}  // namespace pal

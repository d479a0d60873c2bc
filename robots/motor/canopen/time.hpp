#pragma once
// Time as the caller passes it in: an integer count since an arbitrary epoch, so that the
// protocol logic is deterministic (no float drift in timers) and never reads a clock itself.
#include <chrono>

namespace canopen {

using Time = std::chrono::microseconds;

constexpr Time from_seconds(double s) { return Time{static_cast<Time::rep>(s * 1e6 + (s >= 0 ? 0.5 : -0.5))}; }
constexpr double to_seconds(Time t) { return static_cast<double>(t.count()) * 1e-6; }

}  // namespace canopen

#pragma once
// The state Flo's FDs and CMs share within one control tick: the sensors, the wall
// estimate and the command being built. The Brain owns it; node types hold a reference.
#include <cstdint>
#include <optional>
#include <utility>

#include "robots/flo/config.hpp"
#include "robots/flo/pid.hpp"
#include "robots/flo/sensors.hpp"
#include "robots/flo/wall_filter.hpp"
#include "robots/flo/wheel_guard.hpp"

namespace flo {

struct Blackboard {
  explicit Blackboard(const FloConfig& c) : cfg(c), filter(c.filter), pid(c.pid), guard(c.guard) {}
  FloConfig cfg;
  Sensors s;
  double dt = 0.01;
  double v = 0, w = 0;            // body speed and turn rate from odometry
  WallFilter filter;
  Pid pid;
  WheelGuard guard;               // the left wheel against what the left front whisker felt
  // The last pole recognised along a wall (odometry frame): legs along a wall are a desk's,
  // whose front legs and chair a dump must not drive into (DumpLitter).
  std::optional<std::pair<double, double>> wall_leg;
  double last_wall_t = -1e9;      // last time a left whisker touched
  double last_estimate_t = -1e9;  // last time the filter held a wall
  double last_front_hit_t = -1e9; // last time FrontHit held
  double last_front_touch_t = -1e9; // last time a front whisker touched
  // Turning right round an inner corner: a front whisker touched within corner_hold_s.
  bool corner_turn() const { return s.t - last_front_touch_t < cfg.corner_hold_s; }
  Command cmd;
  double tool = 0;                // the brush command, kept between ticks
  std::uint64_t dumps = 0;
  std::uint64_t dumps_given_up = 0;  // no open floor found in time

  // The left whiskers' health (WhiskerMonitor): a stuck one is not used.
  double whisker_conf[2] = {1.0, 1.0};
  bool whisker_ok[2] = {true, true};
  bool left_front_touch() const {
    return whisker_ok[0] && s.whiskers_valid && s.left_front.deflection > cfg.whisker_touch;
  }
  bool left_rear_touch() const { return whisker_ok[1] && s.whiskers_valid && s.left_rear.deflection > cfg.whisker_touch; }
  // Smallest sonar range within +-half_width of a bearing (max range when none).
  double sonar_min(double bearing, double half_width) const;
  // An echo of the front-left (45 deg) beam nearer than `limit` (0: off): an edge between the
  // front-left whisker and the body's side, which the front beam misses and the body's
  // corner would meet.
  bool edge_ahead_left(double limit) const { return limit > 0 && sonar_min(M_PI / 4, 0.3) < limit; }
};

}  // namespace flo

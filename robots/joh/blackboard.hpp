#pragma once
// The state Joh's FDs and CMs share within one control tick: the sensors, what vision and
// radio told it (Perception), and the command being built. The Brain owns it; node types
// hold a reference.
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "robots/joh/config.hpp"
#include "robots/joh/perception.hpp"
#include "robots/joh/steer.hpp"

namespace joh {

struct Sensors {
  double t = 0;            // s (the unit's clock)
  int64_t utime = 0;
  Pose odo;                // odometry from the encoders
  bool motors_ready = true;
  bool bump = false;       // the bumper touches something
  double bump_angle = 0;   // robot frame
  SonarScan sonar;
};

struct Command {
  double v = 0, w = 0;     // m/s, rad/s
  double tool = 0;         // vacuum motor, rad/s (on above 1)
  // The turn guard (steer.hpp turn_guard) holds a turn while something is beside Joh. A CM
  // that deals with a contact itself (a bump, stuck wheels) or must turn to what it servos
  // on near furniture (litter) clears this for its command.
  bool guard_turn = true;
};

struct Blackboard {
  explicit Blackboard(const JohConfig& c) : cfg(c), per(c) {}
  JohConfig cfg;
  Sensors s;
  Perception per;
  Command cmd;
  double last_bump_t = -1e9, last_bump_angle = 0;
  int64_t bumps = 0;       // presses (rising edges)
  int64_t patrol_goals = 0;  // patrol goals reached, seen again or given up (Wander)
  int64_t reverses_held = 0;  // control ticks a reverse waited for something behind Joh
  int64_t turns_held = 0;  // control ticks a turn waited for something beside Joh (turn_guard)
  bool was_pressed = false;
  // Stuck (wheels turning, nothing moving: high-centred on a cable): the odometry says Joh
  // drove or turned, the sonar ranges say nothing around it changed.
  struct Sample {
    double t = 0, path = 0, turned = 0;
    std::vector<double> sonar;
  };
  std::vector<Sample> samples;
  double path = 0, turned = 0;
  double last_stuck_t = -1e9;
  // Something (a person) coming at Joh: from consecutive sonar scans, less Joh's own motion.
  SonarScan last_scan;
  double last_approach_t = -1e9, approach_angle = 0;
  // An echo behind the axle (bearing beyond 90 deg) within reach of the box's corners as it
  // turns (turn_guard.corner_m and margin from the centre): someone standing behind.
  bool echo_behind_corners() const {
    return s.sonar.valid && nearest_echo(s.sonar, cfg.turn_corner_m + cfg.turn_margin_m, true).has_value();
  }
  // Someone came at Joh within turn_guard.person_s (JohConfig::turn_person_s).
  bool person_lately() const { return cfg.turn_person_s > 0 && s.t - last_approach_t < cfg.turn_person_s; }
  int64_t dodges = 0;
  double v = 0;            // body speed from odometry, m/s
  int64_t stuck_events = 0;

  // Sonar echoes of the last steer.echo_memory_s, in odometry (time, point): a chair leg
  // grazes a beam only now and then, and steering must not forget it between. Brain::step
  // adds each new scan's before the CMs steer.
  std::deque<std::pair<double, Point>> echoes;
  int64_t echo_utime = 0;
  void remember_echoes() {
    if (cfg.echo_memory_s <= 0 || !s.sonar.valid || s.sonar.utime == echo_utime) return;
    echo_utime = s.sonar.utime;
    for (const auto& p : sonar_points(s.sonar)) echoes.emplace_back(s.t, compose(per.pose(), p));
    while (!echoes.empty() && s.t - echoes.front().first > cfg.echo_memory_s) echoes.pop_front();
  }
  // The remembered echoes (steer.echo_memory_s; none without the memory) in the robot frame now.
  std::vector<Point> remembered_echoes() const {
    std::vector<Point> o;
    for (const auto& e : echoes) o.push_back(to_local(per.pose(), e.second));
    return o;
  }
  // Everything steering avoids now: free-space obstacles (if vision is up), the last sonar
  // scan and, with the memory, every remembered echo. (The last scan's echoes are among the
  // remembered ones too; dropping its direct copy changes the runs through rounding alone:
  // team seed 1 removed 0.2875 instead of 0.7375, so the figures measured keep it.)
  std::vector<Point> obstacles() const {
    std::vector<Point> o = per.vision_ok() ? per.obstacles_body() : std::vector<Point>{};
    const auto sp = sonar_points(s.sonar);
    o.insert(o.end(), sp.begin(), sp.end());
    const auto mem = remembered_echoes();
    o.insert(o.end(), mem.begin(), mem.end());
    return o;
  }
};

}  // namespace joh

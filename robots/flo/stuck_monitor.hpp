#pragma once
// Notices Flo wedged (caught between legs its sensors did not see, or a caster against a
// cable): the wheels then slip, so the encoders report motion that never happens. Within
// `window_s`, a turn of `turn` rad by odometry while no sonar range changed by `change` m
// (turning changes every range that is not the maximum), or `travel` m driven while no
// echo ahead or behind changed (driving changes those; the side ones move with any wobble
// of the heading, and one ahead that is the beam's edge grazing a wall at the side says
// nothing), is such a wedge; Flo then backs straight out the way it came (Brain).
#include <deque>
#include <vector>

namespace flo {

struct StuckMonitorConfig {
  double window_s = 2.0;
  double turn = 0.8;     // rad turned by odometry within the window
  double travel = 0.3;   // m driven by odometry within the window
  double change = 0.06;  // m: no echo changed by more than this (the sonar noise is 1 cm)
  // The sonar ring (the sim's, sim/world/scenario.hpp SonarSpec): an echo ahead or behind
  // may be the edge of the beam grazing a wall at the side, which driving along it leaves
  // unchanged.
  double ring_radius = 0.2, half_beam = 0.175;
  double graze_tol = 0.05;  // m between that wall and the side echo
};

class StuckMonitor {
 public:
  explicit StuckMonitor(StuckMonitorConfig c = {}) : cfg_(c) {}
  // One control tick: the time, the odometry pose, and the sonar ranges (bearings in the
  // robot frame) when a new reading came (empty otherwise). Returns whether Flo is wedged.
  bool update(double t, double x, double y, double theta, const std::vector<double>& angles,
              const std::vector<double>& sonar, double sonar_max);
  void reset() { hist_.clear(); }
  double window_s() const { return cfg_.window_s; }

 private:
  struct Sample {
    double t, turned, travelled;
    std::vector<double> ranges;
  };
  StuckMonitorConfig cfg_;
  std::deque<Sample> hist_;
  double turned_ = 0, travelled_ = 0, last_x_ = 0, last_y_ = 0, last_theta_ = 0;
  bool first_ = true;
};

}  // namespace flo

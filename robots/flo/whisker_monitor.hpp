#pragma once
// Notices a stuck left whisker (paper 2.1's whiskers are the only sense of the wall, so a
// jammed one must not be trusted): a touching whisker whose reading has not changed at
// all while the other left whisker's reading moved by `other_change` or Flo turned by
// `turn_change` cannot be feeling the surface any more. Its confidence then falls to 0
// within `fall_s`; once its reading moves again it recovers within `recover_s`.
// A free whisker reads its length exactly by design, so only a touching one is judged.
#include <array>

#include "robots/flo/sensors.hpp"

namespace flo {

struct WhiskerMonitorConfig {
  double touch = 0.02;         // deflection above which a whisker touches
  double frozen_s = 0.5;       // unchanged this long at least
  double other_change = 0.03;  // m of total change of the other left whisker meanwhile
  double turn_change = 0.35;   // rad turned meanwhile
  double fall_s = 0.5, recover_s = 5.0;
  double faulty_below = 0.5;   // confidence under which a whisker is not used
};

class WhiskerMonitor {
 public:
  explicit WhiskerMonitor(WhiskerMonitorConfig c = {}) : cfg_(c) {}
  // One control tick: the two left whiskers and the odometry heading.
  void update(double t, const Whisker& left_front, const Whisker& left_rear, double theta);
  // 0 = left_front, 1 = left_rear.
  double confidence(int i) const { return conf_[i]; }
  bool healthy(int i) const { return conf_[i] >= cfg_.faulty_below; }
  bool all_healthy() const { return healthy(0) && healthy(1); }

 private:
  struct Track {
    bool seen = false;
    double last = 0;         // last reading (m)
    double since = 0;        // time it last changed
    double other_var = 0;    // the other whisker's total change since then
    double turned = 0;       // |turn| since then
  };
  WhiskerMonitorConfig cfg_;
  std::array<Track, 2> tr_{};
  std::array<double, 2> conf_{1.0, 1.0};
  double last_t_ = 0, last_theta_ = 0;
  bool first_ = true;
};

}  // namespace flo

#include "robots/flo/whisker_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace flo {

void WhiskerMonitor::update(double t, const Whisker& left_front, const Whisker& left_rear, double theta) {
  const double dt = first_ ? 0.0 : std::max(0.0, t - last_t_);
  const double dth = first_ ? 0.0 : std::abs(std::remainder(theta - last_theta_, 2 * M_PI));
  first_ = false;
  last_t_ = t, last_theta_ = theta;
  const std::array<const Whisker*, 2> w{&left_front, &left_rear};
  std::array<double, 2> change{0, 0};
  for (int i = 0; i < 2; ++i) {
    Track& k = tr_[i];
    change[i] = k.seen ? std::abs(w[i]->distance_m - k.last) : 0.0;
  }
  for (int i = 0; i < 2; ++i) {
    Track& k = tr_[i];
    const double d = w[i]->distance_m;
    if (!k.seen || d != k.last) {
      // It moved: it feels something. Recover.
      const bool was_seen = k.seen;
      k = Track{true, d, t, 0, 0};
      if (was_seen) conf_[i] = std::min(1.0, conf_[i] + dt / cfg_.recover_s);
      continue;
    }
    k.other_var += change[1 - i];
    k.turned += dth;
    const bool touching = w[i]->deflection > cfg_.touch;
    const bool contradicted = k.other_var >= cfg_.other_change || k.turned >= cfg_.turn_change;
    if (touching && t - k.since >= cfg_.frozen_s && contradicted)
      conf_[i] = std::max(0.0, conf_[i] - dt / cfg_.fall_s);
  }
}

}  // namespace flo

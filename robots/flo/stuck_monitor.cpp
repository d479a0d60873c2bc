#include "robots/flo/stuck_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace flo {

bool StuckMonitor::update(double t, double x, double y, double theta, const std::vector<double>& angles,
                          const std::vector<double>& sonar, double sonar_max) {
  if (first_) last_x_ = x, last_y_ = y, last_theta_ = theta, first_ = false;
  turned_ += std::abs(std::remainder(theta - last_theta_, 2 * M_PI));
  travelled_ += std::hypot(x - last_x_, y - last_y_);
  last_x_ = x, last_y_ = y, last_theta_ = theta;
  if (sonar.empty()) return false;
  hist_.push_back({t, turned_, travelled_, sonar});
  while (!hist_.empty() && t - hist_.front().t > cfg_.window_s) hist_.pop_front();
  const Sample& a = hist_.front();
  if (t - a.t < 0.9 * cfg_.window_s) return false;
  const bool turned = turned_ - a.turned >= cfg_.turn, drove = travelled_ - a.travelled >= cfg_.travel;
  if (!turned && !drove) return false;
  // Driving: the echoes ahead and behind that no side wall explains (the beam's edge ray
  // meets a wall at lateral distance L at range L / sin(half_beam)).
  // Which of the window's first echoes count, decided once for the window.
  const auto& r = a.ranges;
  auto grazing = [&](std::size_t i) {
    for (std::size_t j = 0; j < r.size() && j < angles.size(); ++j)
      if (std::abs(std::sin(angles[j])) > 0.9 && r[j] < sonar_max - 0.01 &&
          std::abs(cfg_.ring_radius + r[j] - r[i] * std::sin(cfg_.half_beam)) < cfg_.graze_tol)
        return true;
    return false;
  };
  std::vector<bool> counts(r.size(), turned);
  bool fore_aft = false;
  for (std::size_t i = 0; !turned && i < r.size() && i < angles.size(); ++i) {
    counts[i] = std::abs(std::cos(angles[i])) > 0.9 && !grazing(i);
    fore_aft = fore_aft || (counts[i] && r[i] < sonar_max - 0.01);
  }
  if (!turned && !fore_aft) return false;
  int echoes = 0;
  for (const auto& s : hist_) {
    if (s.ranges.size() != a.ranges.size()) return false;
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      if (!counts[i]) continue;
      const bool none_then = a.ranges[i] >= sonar_max - 0.01, none_now = s.ranges[i] >= sonar_max - 0.01;
      if (none_then && none_now) continue;  // no echo: says nothing
      if (!turned && none_then != none_now) return false;  // driven out of (or into) its range
      ++echoes;
      if (std::abs(s.ranges[i] - a.ranges[i]) > cfg_.change) return false;
    }
  }
  return echoes > 0;
}

}  // namespace flo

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
  bool fore_aft = false;  // an echo ahead or behind, which driving would have changed
  for (std::size_t i = 0; i < a.ranges.size() && i < angles.size(); ++i)
    if (std::abs(std::cos(angles[i])) > 0.9 && a.ranges[i] < sonar_max - 0.01) fore_aft = true;
  if (!turned && !fore_aft) return false;
  int echoes = 0;
  for (const auto& s : hist_) {
    if (s.ranges.size() != a.ranges.size()) return false;
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      if (std::max(s.ranges[i], a.ranges[i]) >= sonar_max - 0.01) continue;  // no echo: says nothing
      ++echoes;
      if (std::abs(s.ranges[i] - a.ranges[i]) > cfg_.change) return false;
    }
  }
  return echoes > 0;
}

}  // namespace flo

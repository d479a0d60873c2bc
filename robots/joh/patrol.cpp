#include "robots/joh/patrol.hpp"

#include <algorithm>
#include <cmath>

namespace joh {

double side_distance(const std::vector<Point>& obstacles, const PatrolConfig& c) {
  double best = -1;
  for (const auto& p : obstacles) {
    const double lateral = c.side * p.y;
    // Beside the body (the side sonar beams, the 45-degree ones a little ahead).
    if (lateral <= 0.0 || p.x < -0.4 || p.x > 1.2 || lateral > c.reach_m) continue;
    // A point ahead at 45 degrees counts at its lateral distance: the wall it belongs to
    // runs beside Joh or across its way ahead.
    if (best < 0 || lateral < best) best = lateral;
  }
  return best;
}

double patrol_heading(const std::vector<Point>& obstacles, const PatrolConfig& c) {
  const double d = side_distance(obstacles, c);
  if (d < 0) return c.side * c.seek_rad;
  return c.side * std::clamp(c.gain * (d - c.lane_m), -c.max_rad, c.max_rad);
}

bool IslandMonitor::update(double ds, double dtheta) {
  path_ += std::abs(ds);
  turn_ += dtheta;
  if (samples_.empty() || path_ - samples_.back().first >= 0.05) samples_.emplace_back(path_, turn_);
  while (samples_.size() > 1 && path_ - samples_.front().first > c_.island_m) samples_.pop_front();
  return c_.side * (turn_ - samples_.front().second) > 2 * M_PI;
}

}  // namespace joh

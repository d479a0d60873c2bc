#include "robots/flo/wheel_guard.hpp"

#include <cmath>

namespace flo {

void WheelGuard::update(double x, double y, double theta, bool wall, bool front_touch, double front_m) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double clear = cfg_.wheel_reach + cfg_.clearance;
  if (wall && front_touch && cfg_.mount_y + front_m < clear) {
    const double bx = cfg_.mount_x, by = cfg_.mount_y + front_m;
    if (cfg_.enabled) pts_.push_back({x + c * bx - s * by, y + s * bx + c * by});
    if (pts_.size() > 64) pts_.erase(pts_.begin());  // a long near surface: its latest part matters
  }
  advice_ = Advice::None;
  std::erase_if(pts_, [&](const P& p) {
    const double fwd = c * (p.x - x) + s * (p.y - y), left = -s * (p.x - x) + c * (p.y - y);
    // Passed, or no longer beside the left wheel's track (turned away, or on the right).
    return fwd < -cfg_.behind || fwd > cfg_.ahead || left < 0 || left > 2 * clear;
  });
  for (const auto& p : pts_) {
    const double left = -s * (p.x - x) + c * (p.y - y);
    if (left < clear) advice_ = Advice::TurnOut;
    else if (advice_ == Advice::None) advice_ = Advice::Hold;
  }
}

}  // namespace flo

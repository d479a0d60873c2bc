#include "robots/motor/drive/velocity_profile.hpp"

#include <cmath>

namespace motor::drive {
namespace {
double approach(double from, double to, double max_step) {
  if (std::abs(to - from) <= max_step) return to;
  return from + (to > from ? max_step : -max_step);
}
}  // namespace

void VelocityProfile::step(double target, double acceleration, double deceleration, double dt) {
  if (dt <= 0) return;
  if (demand_ != 0 && target * demand_ < 0) {
    // Reversal: brake to zero, then spend the rest of the step accelerating.
    const double t_stop = std::abs(demand_) / deceleration;
    if (deceleration <= 0 || t_stop > dt) {
      demand_ = approach(demand_, 0.0, deceleration * dt);
      return;
    }
    demand_ = 0.0;
    dt -= t_stop;
  }
  const bool speeding_up = std::abs(target) > std::abs(demand_);
  demand_ = approach(demand_, target, (speeding_up ? acceleration : deceleration) * dt);
}

}  // namespace motor::drive

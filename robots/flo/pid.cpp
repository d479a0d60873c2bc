#include "robots/flo/pid.hpp"

#include <algorithm>

namespace flo {

double Pid::update(double e, double de, double dt) {
  const double trial = cfg_.kp * e + cfg_.ki * (integral_ + e * dt) + cfg_.kd * de;
  const bool saturated = trial > cfg_.out_max || trial < cfg_.out_min;
  // Integrate only when that does not push a saturated output further (anti-windup).
  if (!saturated || (trial > cfg_.out_max) != (e > 0))
    integral_ = std::clamp(integral_ + e * dt, -cfg_.i_limit, cfg_.i_limit);
  return std::clamp(cfg_.kp * e + cfg_.ki * integral_ + cfg_.kd * de, cfg_.out_min, cfg_.out_max);
}

}  // namespace flo

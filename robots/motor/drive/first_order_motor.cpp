#include "robots/motor/drive/first_order_motor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motor::drive {

FirstOrderMotor::FirstOrderMotor(FirstOrderMotorParams p) : p_(p) {
  if (!(p_.tau > 0) || !(p_.coast_tau > 0) || !(p_.max_velocity > 0))
    throw std::invalid_argument(fmt::format("FirstOrderMotor: tau {}, coast_tau {} and max_velocity {} must be > 0",
                                            p_.tau, p_.coast_tau, p_.max_velocity));
}

HardwareState FirstOrderMotor::read() { return {position_, velocity_, fault_}; }

void FirstOrderMotor::write(const HardwareCommand& command) { command_ = command; }

void FirstOrderMotor::step(double dt) {
  if (dt <= 0) return;
  const bool driven = command_.enabled && fault_ == 0;
  const double goal = driven ? std::clamp(command_.velocity, -p_.max_velocity, p_.max_velocity) : 0.0;
  const double tau = driven ? p_.tau : p_.coast_tau;
  const double decay = std::exp(-dt / tau);
  // v(t) = goal + (v0 - goal) e^{-t/tau}; its integral gives the position exactly.
  position_ += goal * dt + (velocity_ - goal) * tau * (1.0 - decay);
  velocity_ = goal + (velocity_ - goal) * decay;
}

}  // namespace motor::drive

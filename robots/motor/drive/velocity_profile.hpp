#pragma once
// The profile velocity generator of CiA 402 mode 3: the demand velocity moves towards the
// target at the profile acceleration when speeding up and the deceleration when slowing down;
// a reversal decelerates to zero first. Units are the drive's (increments/s, increments/s^2).
namespace motor::drive {

class VelocityProfile {
 public:
  double demand() const { return demand_; }
  void reset(double v = 0.0) { demand_ = v; }

  // Advances by dt seconds towards `target`.
  void step(double target, double acceleration, double deceleration, double dt);

 private:
  double demand_ = 0.0;
};

}  // namespace motor::drive

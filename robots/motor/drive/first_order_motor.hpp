#pragma once
// A simple motor for testing drives alone (`drive_node --standalone`): the shaft speed follows
// the commanded speed as a first-order lag with time constant `tau`; with the power stage
// off it coasts down with `coast_tau`. Stepped by its owner with the elapsed time.
#include "robots/motor/drive/motor_hardware.hpp"

namespace motor::drive {

struct FirstOrderMotorParams {
  double tau = 0.02;           // s, closed-loop speed response of an enabled drive
  double coast_tau = 0.5;      // s, friction decay with the power stage off
  double max_velocity = 60.0;  // rad/s the motor can reach at all
};

class FirstOrderMotor : public MotorHardware {
 public:
  explicit FirstOrderMotor(FirstOrderMotorParams p = {});

  HardwareState read() override;
  void write(const HardwareCommand& command) override;

  // Advances the exact solution of the lag by `dt` seconds.
  void step(double dt);

  void inject_fault(uint16_t code) { fault_ = code; }
  void clear_fault() { fault_ = 0; }
  void set_state(double position, double velocity) { position_ = position; velocity_ = velocity; }
  const HardwareCommand& command() const { return command_; }

 private:
  FirstOrderMotorParams p_;
  HardwareCommand command_;
  double position_ = 0.0;
  double velocity_ = 0.0;
  uint16_t fault_ = 0;
};

}  // namespace motor::drive

#pragma once
// What a drive node drives: the power stage and encoder of one motor, in SI units at the
// output shaft (the wheel or the tool). The sim (over LCM) or FirstOrderMotor implement it;
// the drive calls read() and write() once per update, like a ros2_control hardware component.
#include <cstdint>

namespace motor::drive {

struct HardwareState {
  double position = 0.0;  // rad, as the encoder counts it (not wrapped)
  double velocity = 0.0;  // rad/s
  uint16_t fault = 0;     // an EMCY error code (0x2310 over-current, ...) while faulty, else 0
};

struct HardwareCommand {
  double velocity = 0.0;  // rad/s the power stage should follow
  bool enabled = false;   // false: power stage off, the motor coasts
};

class MotorHardware {
 public:
  virtual ~MotorHardware() = default;
  virtual HardwareState read() = 0;
  virtual void write(const HardwareCommand& command) = 0;
};

}  // namespace motor::drive

#pragma once
// The drives' hardware when the wheels are the sim's: encoder readings from
// DRIVE_STATE_<ROBOT>, power-stage commands collected for DRIVE_CMD_<ROBOT>.
// The tool (brush or vacuum motor) is a first-order motor here; the sim only needs
// to know whether it runs.
#include <array>

#include "cleaning/drive_command_t.hpp"
#include "cleaning/drive_state_t.hpp"
#include "robots/motor/drive/first_order_motor.hpp"
#include "robots/motor/drive/motor_hardware.hpp"

namespace drive_node {

class SimWheel final : public motor::drive::MotorHardware {
 public:
  motor::drive::HardwareState read() override { return state_; }
  void write(const motor::drive::HardwareCommand& c) override { command_ = c; }
  void set_state(double position, double velocity) {
    state_.position = position;
    state_.velocity = velocity;
  }
  const motor::drive::HardwareCommand& command() const { return command_; }

 private:
  motor::drive::HardwareState state_;
  motor::drive::HardwareCommand command_;
};

class SimHardware {
 public:
  explicit SimHardware(std::string robot) : robot_(std::move(robot)) {}
  void on_state(const cleaning::drive_state_t& s);
  // The command for the sim from what the drives wrote last.
  cleaning::drive_command_t command(int64_t utime) const;
  void step_tool(double dt) { tool_.step(dt); }

  SimWheel& left() { return wheels_[0]; }
  SimWheel& right() { return wheels_[1]; }
  motor::drive::FirstOrderMotor& tool() { return tool_; }
  bool have_state() const { return have_state_; }
  int64_t last_state_utime() const { return last_utime_; }

  static constexpr double kToolOnRadS = 1.0;   // a tool motor turning faster than this is on

 private:
  std::string robot_;
  std::array<SimWheel, 2> wheels_;
  motor::drive::FirstOrderMotor tool_;
  bool have_state_ = false;
  int64_t last_utime_ = -1;
};

}  // namespace drive_node

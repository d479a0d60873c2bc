#pragma once
// A robot controller's wheels and tool: the CANopen master on the robot's own CAN bus,
// joined to the unit's loop. Behaviours see wheel speeds, odometry and a ready flag, never
// frames. In lockstep the unit's tick is acknowledged only when the master's cycle has
// settled (MotorMaster::cycle_settled), so a run is reproducible.
#include <deque>
#include <memory>
#include <string>

#include "cleaning/odometry_t.hpp"
#include "pal/can/bus.hpp"
#include "pal/unit/unit.hpp"
#include "robots/motor/master/motor_master.hpp"

namespace robots {

class MotorBus {
 public:
  // Reads `motor_bus` from the unit's parameters (wheel geometry, timing; nodes default to
  // the robot's 1, 2, 3) and opens `url`.
  MotorBus(pal::Unit& unit, const std::string& robot, const std::string& url);

  // Call once per control cycle of the unit's clock, after setting the commands.
  void cycle(int64_t now_us);
  // Wheel speeds in rad/s; body speed (m/s) and turn rate (rad/s) for behaviours.
  void command_wheels(double left, double right) { master_->command_wheels(left, right); }
  void command_body(double v, double w);
  void command_tool(double rad_s) { master_->command_tool(rad_s); }
  bool ready() const { return master_->ready(); }
  motor::master::OdometryEstimate odometry() const { return master_->odometry(); }
  const motor::master::MasterHealth& health() const { return master_->health(); }
  const motor::master::MasterConfig& config() const { return master_->config(); }
  cleaning::odometry_t odometry_msg(int64_t utime) const;
  int64_t settle_timeouts() const { return settle_timeouts_; }

 private:
  void on_frames();
  void process(const pal::can::Frame& f);
  void settle();
  pal::Unit& unit_;
  std::string robot_;
  std::unique_ptr<pal::can::Bus> bus_;
  std::unique_ptr<motor::master::MotorMaster> master_;
  bool holding_ = false;
  std::deque<pal::can::Frame> pending_;   // lockstep: frames that arrived between ticks
  int64_t hold_start_us_ = 0;
  double settle_timeout_s_ = 2.0;
  bool drives_silent_ = false;   // the last cycle timed out: do not wait as long again
  int64_t settle_timeouts_ = 0;
  int64_t send_errors_ = 0;
  double last_v_ = 0, last_w_ = 0;
  bool started_ = false;
};

}  // namespace robots

#include "robots/motor/drive_node/sim_hardware.hpp"

#include <cmath>

namespace drive_node {

void SimHardware::on_state(const cleaning::drive_state_t& s) {
  for (int i = 0; i < 2; ++i) wheels_[static_cast<size_t>(i)].set_state(s.wheel_pos[i], s.wheel_vel[i]);
  have_state_ = true;
  last_utime_ = s.utime;
}

cleaning::drive_command_t SimHardware::command(int64_t utime) const {
  cleaning::drive_command_t c{};
  c.utime = utime;
  c.robot = robot_;
  for (int i = 0; i < 2; ++i) {
    const auto& w = wheels_[static_cast<size_t>(i)].command();
    c.wheel_vel[i] = w.enabled ? w.velocity : 0.0;
    c.wheel_enabled[i] = w.enabled;
  }
  const auto& t = tool_.command();
  c.tool_on = t.enabled && std::abs(t.velocity) > kToolOnRadS;
  c.tool_action = 0;
  return c;
}

}  // namespace drive_node

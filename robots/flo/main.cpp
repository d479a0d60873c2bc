// `flo`: Flo's controller (brush, whiskers, wall following).
// Its motors only over its own CAN bus, through the CANopen master.
#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"
#include "robots/base/motor_bus.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("flo", "flo: Flo's controller");
  std::string bus = "auto:vcan0:239.74.163.2:43113";
  m.app().add_option("--bus", bus, "the motor CAN bus URL")->capture_default_str();
  std::unique_ptr<robots::MotorBus> motors;
  return m.run(argc, argv, [&](pal::Unit& u) {
    const double rate = u.params().get<double>("control_hz", 100.0);
    motors = std::make_unique<robots::MotorBus>(u, "flo", bus);
    u.every(rate, "control", [&](int64_t now) {
      motors->command_body(0.0, 0.0);
      motors->cycle(now);
      u.lcm().publish("ODOMETRY_FLO", motors->odometry_msg(now));
    });
  });
}

// `drive_node`: hardware-style CANopen CiA 402 drives of one robot
#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("drive_node", "drive_node: hardware-style CANopen CiA 402 drives of one robot");
  std::string bus, robot;
  bool standalone = false;
  m.app().add_option("--bus", bus, "CAN bus URL (socketcan:vcan0, udpmc:239.74.163.2:43113, auto:vcan0)")->required();
  m.app().add_option("--robot", robot, "flo or joh")->required()->check(CLI::IsMember({"flo", "joh"}));
  m.app().add_flag("--standalone", standalone, "drive a simple motor model instead of the sim");
  return m.run(argc, argv, [&](pal::Unit& u) {
    const double rate = u.params().get<double>("control_hz", 100.0);
    u.every(rate, "control", [](int64_t) {});
  });
}

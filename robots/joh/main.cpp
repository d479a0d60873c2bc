// `joh`: Joh's controller (vacuum, camera)
#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("joh", "joh: Joh's controller (vacuum, camera)");
  std::string bus = "auto:vcan1";
  m.app().add_option("--bus", bus, "the motor CAN bus URL")->capture_default_str();
  return m.run(argc, argv, [&](pal::Unit& u) {
    const double rate = u.params().get<double>("control_hz", 100.0);
    u.every(rate, "control", [](int64_t) {});
  });
}

// `unix_host`: the UNIX host: radio relay between robots and the vision server
#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("unix_host", "unix_host: the UNIX host: radio relay between robots and the vision server");

  return m.run(argc, argv, [&](pal::Unit& u) {
    const double rate = u.params().get<double>("control_hz", 100.0);
    u.every(rate, "control", [](int64_t) {});
  });
}

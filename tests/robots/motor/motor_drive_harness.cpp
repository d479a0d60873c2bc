// Test tool: one robot's drive nodes with first-order motors on a pal_can bus, for the
// python-canopen interoperability tests. `--eds FILE` writes node 1's EDS and exits.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <fstream>
#include <iostream>

#include "bus_runner.hpp"
#include "robots/motor/drive/drive_set.hpp"
#include "robots/motor/drive/eds.hpp"
#include "robots/motor/drive/first_order_motor.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  using namespace motor;
  CLI::App app("motor_drive_harness: CiA 402 drive nodes on a CAN bus (test tool)");
  std::string url = "udpmc:239.74.163.2:43113", robot = "flo", eds;
  double seconds = 10;
  app.add_option("--bus", url, "pal_can bus URL");
  app.add_option("--robot", robot, "flo or joh")->check(CLI::IsMember({"flo", "joh"}));
  app.add_option("--seconds", seconds, "run time");
  app.add_option("--eds", eds, "write the EDS of node 1 to this file and exit");
  CLI11_PARSE(app, argc, argv);

  auto configs = drive::robot_drives(robot);
  std::vector<drive::FirstOrderMotor> motors(configs.size());
  std::vector<drive::MotorHardware*> hw;
  for (auto& m : motors) hw.push_back(&m);
  if (!eds.empty()) {
    drive::DriveNode n(configs[0], motors[0], nullptr);
    std::ofstream(eds) << drive::to_eds(n.od(), configs[0]);
    return 0;
  }
  std::unique_ptr<pal::can::Bus> bus;
  try {
    bus = pal::can::open(url);
  } catch (const std::exception& e) {
    std::cerr << "motor_drive_harness: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  drive::DriveSet drives(configs, hw, [&](const pal::can::Frame& f) { bus->send(f); });
  canopen::Time last = testing::steady_now();
  drives.power_on(last);
  std::cout << "ready" << std::endl;
  testing::run_loop(
      {{bus.get(), [&](const pal::can::Frame& f, canopen::Time now) { drives.on_frame(f, now); }}},
      std::chrono::milliseconds(1),
      [&](canopen::Time now) {
        for (auto& m : motors) m.step(canopen::to_seconds(now - last));
        last = now;
        drives.update(now);
      },
      canopen::from_seconds(seconds), [] { return g_stop != 0; });
  for (size_t i = 0; i < drives.size(); ++i) {
    auto& n = drives.node(i);
    const auto& s = n.stats();
    std::cout << fmt::format(
        "node={} state=\"{}\" nmt=0x{:02X} velocity={:.4f} position={:.4f} rpdos={} tpdos={} sdo={} aborts={} "
        "rejected={} heartbeat_timeouts={}\n",
        n.id(), canopen::cia402::state_name(n.state()), static_cast<int>(n.nmt_state()), motors[i].read().velocity,
        motors[i].read().position, s.rpdos_applied, s.tpdos_sent, s.sdo_requests, s.sdo_aborts_sent, s.rejected,
        s.heartbeat_timeouts);
  }
  return 0;
}

// `flo`: Flo's controller (brush, whiskers, wall following, its ABBA network).
// Its motors only over its own CAN bus, through the CANopen master; whiskers and sonar from
// the sim over LCM; announcements for Joh on RADIO_TX_FLO.
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cleaning/radio_t.hpp"
#include "cleaning/sonar_t.hpp"
#include "cleaning/whiskers_t.hpp"
#include "pal/unit/unit.hpp"
#include "robots/base/motor_bus.hpp"
#include "robots/flo/brain.hpp"

namespace {

flo::Whisker whisker(const cleaning::whiskers_t& m, const std::string& name) {
  for (int i = 0; i < m.n; ++i)
    if (m.names[i] == name) return {m.distance_m[i], m.length_m[i], m.deflection[i]};
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  pal::UnitMain m("flo", "flo: Flo's controller");
  std::string bus = "auto:vcan0:239.74.163.2:43113";
  m.app().add_option("--bus", bus, "the motor CAN bus URL")->capture_default_str();
  std::unique_ptr<robots::MotorBus> motors;
  std::unique_ptr<flo::Brain> brain;
  flo::Sensors sensors;
  int32_t seq = 0;
  std::string last_active;
  return m.run(argc, argv, [&](pal::Unit& u) {
    const double rate = u.params().get<double>("control_hz", 100.0);
    const flo::FloConfig cfg = flo::FloConfig::load(u.params());
    std::filesystem::path net = cfg.network;
    if (net.is_relative()) net = std::filesystem::path(pal::config_dir()) / net;
    brain = std::make_unique<flo::Brain>(cfg, net.string());
    motors = std::make_unique<robots::MotorBus>(u, "flo", bus);
    u.lcm().subscribe<cleaning::whiskers_t>("WHISKERS_FLO", [&](const cleaning::whiskers_t& w, const std::string&, int64_t) {
      sensors.whiskers_valid = true;
      sensors.left_front = whisker(w, "left_front");
      sensors.left_rear = whisker(w, "left_rear");
      sensors.front_left = whisker(w, "front_left");
      sensors.front_right = whisker(w, "front_right");
    });
    u.lcm().subscribe<cleaning::sonar_t>("SONAR_FLO", [&](const cleaning::sonar_t& s, const std::string&, int64_t) {
      sensors.sonar_valid = true;
      sensors.sonar_angle.assign(s.angle_rad.begin(), s.angle_rad.end());
      sensors.sonar_range.assign(s.range_m.begin(), s.range_m.end());
      sensors.sonar_max = s.max_range_m;
    });
    u.every(rate, "control", [&](int64_t now) {
      const auto odo = motors->odometry();
      sensors.t = static_cast<double>(now) * 1e-6;
      sensors.x = odo.pose.x;
      sensors.y = odo.pose.y;
      sensors.theta = odo.pose.theta;
      sensors.motors_ready = motors->ready();
      const flo::Command c = brain->step(sensors);
      if (brain->active() != last_active) {
        last_active = brain->active();
        spdlog::debug("flo: t={:.2f} active {}", sensors.t, last_active.empty() ? "(none)" : last_active);
      }
      for (const auto& a : c.announcements) {
        cleaning::radio_t r;
        r.utime = now;
        r.src = "flo";
        r.dst = "joh";
        r.seq = seq++;
        r.kind = a.kind;
        r.size = static_cast<int32_t>(a.payload.size());
        r.payload.assign(a.payload.begin(), a.payload.end());
        u.lcm().publish("RADIO_TX_FLO", r);
        spdlog::info("flo: t={:.2f} radio {} ({} bytes)", sensors.t, a.kind, a.payload.size());
      }
      motors->command_body(c.v, c.w);
      motors->command_tool(c.tool);
      motors->cycle(now);
      u.lcm().publish("ODOMETRY_FLO", motors->odometry_msg(now));
    });
  });
}

// `joh`: Joh's controller (vacuum, bump sensor, sonar, camera; paper sections 2 and 2.2).
// Its motors and vacuum only over its own CAN bus, through the CANopen master; bump and
// sonar from the sim over LCM; all vision through the vision server and back over its
// radio link through unix_host (JOH/VISION_*); Flo's announcements on RADIO_RX_JOH,
// acknowledged on RADIO_TX_JOH; track requests up its radio link (JOH/VISION_TRACK).
// Its ABBA network is on LCM (ABBA_STATE_JOH, ABBA_COMMAND_JOH, learnt state).
#include <spdlog/spdlog.h>

#include <filesystem>

#include "cleaning/bump_t.hpp"
#include "cleaning/flo_pose_t.hpp"
#include "cleaning/free_space_t.hpp"
#include "cleaning/litter_seen_t.hpp"
#include "cleaning/odometry_t.hpp"
#include "cleaning/radio_t.hpp"
#include "cleaning/sonar_t.hpp"
#include "pal/unit/unit.hpp"
#include "robots/abba/lcm/network_node.hpp"
#include "robots/base/motor_bus.hpp"
#include "robots/base/reliable_radio.hpp"
#include "robots/joh/brain.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("joh", "joh: Joh's controller");
  std::string bus = "auto:vcan1:239.74.163.2:43114";
  m.app().add_option("--bus", bus, "the motor CAN bus URL")->capture_default_str();
  std::unique_ptr<robots::MotorBus> motors;
  std::unique_ptr<joh::Brain> brain;
  std::unique_ptr<abba::lcm::NetworkNode> node;
  robots::ReliableReceiver receiver("joh");
  joh::Sensors sensors;
  std::string last_active;
  int64_t sightings = 0;     // pile estimates placed by the camera, logged when it changes
  int64_t place_events = 0;  // pile places learnt + looks + forgotten, logged when it changes
  return m.run(argc, argv, [&](pal::Unit& u) {
    const double rate = u.params().get<double>("control_hz", 100.0);
    const joh::JohConfig cfg = joh::JohConfig::load(u.params());
    std::filesystem::path net = cfg.network;
    if (net.is_relative()) net = std::filesystem::path(pal::config_dir()) / net;
    brain = std::make_unique<joh::Brain>(cfg, net.string());
    node = std::make_unique<abba::lcm::NetworkNode>(u, brain->network(), brain->registry(),
                                                    abba::lcm::NodeOptions::from_params(u.params(), "joh"));
    motors = std::make_unique<robots::MotorBus>(u, "joh", bus);
    auto now_s = [&u] { return static_cast<double>(u.clock().now_us()) * 1e-6; };
    u.lcm().subscribe<cleaning::sonar_t>("SONAR_JOH", [&](const cleaning::sonar_t& s, const std::string&, int64_t) {
      sensors.sonar.valid = true;
      sensors.sonar.angle.assign(s.angle_rad.begin(), s.angle_rad.end());
      sensors.sonar.range.assign(s.range_m.begin(), s.range_m.end());
      sensors.sonar.max_range = s.max_range_m;
      sensors.sonar.utime = s.utime;
    });
    u.lcm().subscribe<cleaning::bump_t>("BUMP_JOH", [&](const cleaning::bump_t& b, const std::string&, int64_t) {
      sensors.bump = b.pressed;
      sensors.bump_angle = b.angle_rad;
    });
    u.lcm().subscribe<cleaning::free_space_t>("JOH/VISION_FREE_SPACE",
        [&, now_s](const cleaning::free_space_t& f, const std::string&, int64_t) { brain->perception().on_free_space(f, now_s()); });
    u.lcm().subscribe<cleaning::litter_seen_t>("JOH/VISION_LITTER",
        [&, now_s](const cleaning::litter_seen_t& l, const std::string&, int64_t) { brain->perception().on_litter(l, now_s()); });
    u.lcm().subscribe<cleaning::flo_pose_t>("JOH/VISION_FLO",
        [&, now_s](const cleaning::flo_pose_t& f, const std::string&, int64_t) { brain->perception().on_flo(f, now_s()); });
    u.lcm().subscribe<cleaning::radio_t>("RADIO_RX_JOH", [&, now_s](const cleaning::radio_t& r, const std::string& ch, int64_t) {
      const auto res = receiver.on_receive(r, u.clock().now_us());
      if (res.ack) u.lcm().publish("RADIO_TX_JOH", *res.ack);
      if (!res.fresh) return;
      const std::string what = brain->perception().on_radio(r.kind, std::vector<unsigned char>(r.payload.begin(), r.payload.end()),
                                                           r.utime, now_s());
      if (!what.empty()) spdlog::info("joh: t={:.2f} {}: {} (seq {})", now_s(), ch, what, r.seq);
    }, 100);

    auto& h = u.health();
    auto c = [&h](const std::string& name, std::function<double()> f) { h.add_counter(name, std::move(f)); };
    auto& per = brain->perception();
    c("dumps_announced", [&per] { return static_cast<double>(per.dumps_announced); });
    c("piles_announced", [&per] { return static_cast<double>(per.piles_announced); });
    c("piles_seen_made", [&per] { return static_cast<double>(per.piles_placed); });
    c("piles_unplaced", [&per] { return static_cast<double>(per.piles_unplaced); });
    c("piles_reckoned", [&per] { return static_cast<double>(per.piles_reckoned); });
    c("flo_odometry_msgs", [&per] { return static_cast<double>(per.flo_odometry_msgs); });
    c("piles_claimed", [&per] { return static_cast<double>(per.piles_claimed); });
    c("piles_abandoned", [&per] { return static_cast<double>(per.piles_abandoned); });
    c("bumps", [&] { return static_cast<double>(brain->blackboard().bumps); });
    c("dodges", [&] { return static_cast<double>(brain->blackboard().dodges); });
    c("stuck_events", [&] { return static_cast<double>(brain->blackboard().stuck_events); });
    c("turns_held", [&] { return static_cast<double>(brain->blackboard().turns_held); });
    c("reverses_held", [&] { return static_cast<double>(brain->blackboard().reverses_held); });
    c("look_backs", [&per] { return static_cast<double>(per.look_backs); });
    c("pile_rechecks", [&per] { return static_cast<double>(per.pile_rechecks); });
    c("piles_sighted", [&per] { return static_cast<double>(per.piles_sighted); });
    c("pile_places_learnt", [&per] { return static_cast<double>(per.pile_places().learnt); });
    c("pile_places_forgotten", [&per] { return static_cast<double>(per.pile_places().forgotten); });
    c("pile_place_revisits", [&per] { return static_cast<double>(per.pile_places().revisits); });
    c("patrol_goals", [&] { return static_cast<double>(brain->blackboard().patrol_goals); });
    c("vision_ok", [&per] { return per.vision_ok() ? 1.0 : 0.0; });
    c("vision_msgs", [&per] { return static_cast<double>(per.free_space_msgs + per.litter_msgs + per.flo_msgs); });
    c("flo_visible_msgs", [&per] { return static_cast<double>(per.flo_visible_msgs); });
    c("flo_rejected_msgs", [&per] { return static_cast<double>(per.flo_rejected_msgs); });
    c("stale_results", [&per] { return static_cast<double>(per.stale_results); });
    c("radio_received", [&] { return static_cast<double>(receiver.stats().received); });
    c("radio_duplicates", [&] { return static_cast<double>(receiver.stats().duplicates); });

    u.every(rate, "control", [&, now_s](int64_t now) {
      const auto odo = motors->odometry();
      sensors.t = static_cast<double>(now) * 1e-6;
      sensors.utime = now;
      sensors.odo = {odo.pose.x, odo.pose.y, odo.pose.theta};
      sensors.motors_ready = motors->ready();
      const joh::Command cmd = brain->step(sensors);
      if (const auto& pp = brain->perception().pile_places(); pp.learnt + pp.revisits + pp.forgotten != place_events) {
        place_events = pp.learnt + pp.revisits + pp.forgotten;
        spdlog::info("joh: t={:.2f} pile places: {} known, {} learnt, {} looks, {} forgotten", sensors.t, pp.places().size(),
                     pp.learnt, pp.revisits, pp.forgotten);
      }
      if (const auto& pe = brain->perception(); pe.piles_sighted != sightings) {
        sightings = pe.piles_sighted;
        spdlog::info("joh: t={:.2f} pile {} in view: its estimate moved {:.2f} m to where the camera sees it", sensors.t,
                     pe.last_sighting.first, pe.last_sighting.second);
      }
      if (brain->active() != last_active) {
        last_active = brain->active();
        spdlog::debug("joh: t={:.2f} active {}", sensors.t, last_active.empty() ? "(none)" : last_active);
      }
      if (const auto tr = brain->track_request()) {
        u.lcm().publish("JOH/VISION_TRACK", *tr);
        spdlog::info("joh: t={:.2f} asking the vision server to track Flo", sensors.t);
      }
      for (const auto& p : brain->perception().take_new_piles()) {
        // For the report: the estimate relative to Joh now, to compare with the sim's truth.
        const joh::Point b = joh::to_local(brain->perception().pose(), p.p);
        cleaning::odometry_t e{};
        e.utime = now;
        e.robot = "joh";
        e.pose = {b.x, b.y, 0.0};
        e.distance_m = p.id;
        e.v = p.announced_t;
        // Placed from a sighting (the paper's experiment) or from Flo's reckoned pose: the
        // report tells them apart.
        u.lcm().publish(p.reckoned ? "JOH_PILE_RECKONED" : "JOH_PILE_ESTIMATE", e);
        spdlog::info("joh: t={:.2f} pile {} placed{} at ({:.2f}, {:.2f}) in odometry, ({:.2f}, {:.2f}) from Joh", sensors.t,
                     p.id, p.reckoned ? " by Flo's odometry" : "", p.p.x, p.p.y, b.x, b.y);
      }
      motors->command_body(cmd.v, cmd.w);
      motors->command_tool(cmd.tool);
      motors->cycle(now);
      u.lcm().publish("ODOMETRY_JOH", motors->odometry_msg(now));
    });
  });
}

// `sim`: the laboratory, the robots' bodies and sensors, and the clock of a run.
#include <fstream>

#include <spdlog/spdlog.h>

#include "pal/core/clock.hpp"
#include "pal/unit/unit.hpp"
#include "sim/app/bridge.hpp"
#include "sim/app/clock_loop.hpp"
#include "sim/world/world.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("sim", "sim: the simulated laboratory and the clock of a run");
  sim_app::ClockLoopOptions opt;
  std::string scenario = pal::config_dir() + "/scenarios/lab.yaml";
  std::string map_out, metrics_out;
  uint64_t seed = 1;
  std::vector<std::string> robots{"flo", "joh"};
  bool no_camera = false;
  m.app().add_option("--scenario", scenario, "scenario YAML")->capture_default_str();
  m.app().add_option("--seed", seed, "random seed (litter, people, noise, ODE)")->capture_default_str();
  m.app().add_option("--duration", opt.duration_s, "sim seconds to run (0 = until stopped)")->capture_default_str();
  m.app().add_option("--rtf", opt.rtf, "real-time factor outside lockstep (0 = unpaced)")->capture_default_str();
  m.app().add_option("--robots", robots, "robots to place (of the scenario's)")->delimiter(',');
  m.app().add_option("--participants", opt.participants, "lockstep participants to wait for")->delimiter(',');
  m.app().add_option("--map", map_out, "write the top-down map PNG here at the end");
  m.app().add_option("--metrics-out", metrics_out, "write the final measurements (JSON) here at the end");
  m.app().add_flag("--no-camera", no_camera, "do not render cameras");
  return m.run(argc, argv, [&](pal::Unit& u) {
    auto& p = u.params();
    opt.lockstep = u.options().lockstep;
    opt.tick_hz = p.get<double>("tick_hz", 100.0);
    opt.start_timeout_s = p.get<double>("start_timeout_s", 30.0);
    sim_app::Rates rates;
    rates.whiskers_hz = p.get<double>("rates.whiskers_hz", rates.whiskers_hz);
    rates.sonar_hz = p.get<double>("rates.sonar_hz", rates.sonar_hz);
    rates.bump_hz = p.get<double>("rates.bump_hz", rates.bump_hz);
    rates.truth_hz = p.get<double>("rates.truth_hz", rates.truth_hz);
    rates.litter_hz = p.get<double>("rates.litter_hz", rates.litter_hz);
    rates.metrics_hz = p.get<double>("rates.metrics_hz", rates.metrics_hz);
    rates.camera_model_hz = p.get<double>("rates.camera_model_hz", rates.camera_model_hz);
    const bool camera = p.get<bool>("camera", true);   // read even with --no-camera
    rates.camera = camera && !no_camera;
    u.params().finish();

    auto sc = cleaning::sim::loadScenario(scenario);
    sc.seed = seed;
    std::erase_if(sc.robots, [&](const cleaning::sim::RobotSpec& r) {
      return std::find(robots.begin(), robots.end(), r.name) == robots.end();
    });
    for (const auto& r : robots) {
      if (std::none_of(sc.robots.begin(), sc.robots.end(), [&](const auto& s) { return s.name == r; }))
        throw pal::Error("--robots: scenario {} has no robot '{}'", scenario, r);
    }
    cleaning::sim::World world(std::move(sc));
    sim_app::Bridge bridge(u, world, rates);
    sim_app::ClockLoop loop(u, opt);
    u.add_loop_stats([&loop] { return loop.stats(); });
    u.health().add_counter("sim_seconds", [&world] { return world.time(); });
    u.health().add_counter("camera_frames", [&bridge] { return static_cast<double>(bridge.camera_frames()); });
    u.health().add_counter("drive_commands", [&bridge] { return static_cast<double>(bridge.commands()); });
    u.health().add_counter("lockstep_resends", [&loop] { return static_cast<double>(loop.resends()); });
    u.health().add_counter("litter_on_floor", [&world] { return world.metrics().litter.on_floor; });
    u.health().set_state("running", "scenario " + world.scenario().name);
    spdlog::info("scenario {} ({}), seed {}, {} robot(s), {} litter particles", world.scenario().name, scenario, seed,
                 world.robotCount(), world.litter().size());
    const auto res = loop.run([&](int64_t tick, int64_t t) { bridge.tick(tick, t, loop.tick_us()); });
    bridge.publish_metrics(static_cast<int64_t>(world.time() * 1e6));
    spdlog::info("ran {} ticks: {:.2f} sim s in {:.2f} wall s ({:.1f}x real time){}{}", res.ticks, res.sim_s,
                 res.wall_s, res.wall_s > 0 ? res.sim_s / res.wall_s : 0.0,
                 res.resends == 0 ? "" : fmt::format(", {} ticks published again (late: {})", res.resends, res.late),
                 res.dropped.empty() ? "" : fmt::format(", dropped participants: {}", fmt::join(res.dropped, ",")));
    spdlog::info("state hash {:016x}", world.stateHash());
    // Timed: it is most of the sim's stop, which the launcher wants within 2 s.
    const int64_t t_out = pal::monotonic_us();
    if (!map_out.empty()) world.writeMap(map_out);
    if (!metrics_out.empty()) {
      std::ofstream f(metrics_out);
      if (!f) throw pal::Error("--metrics-out {}: cannot write", metrics_out);
      f << bridge.metrics_json() << "\n";
    }
    if (!map_out.empty() || !metrics_out.empty())
      spdlog::info("map and final measurements written in {:.1f} ms", static_cast<double>(pal::monotonic_us() - t_out) * 1e-3);
    // The world, the bridge and the loop end with this scope: stop (and say so in the
    // last HEALTH) while they are still alive.
    u.stop();
    u.finish_run();
    u.add_loop_stats(nullptr);
  });
}

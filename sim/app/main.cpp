// `sim`: the laboratory, the robots' bodies and sensors, and the clock of a run.
#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"
#include "sim/app/clock_loop.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("sim", "sim: the simulated laboratory and the clock of a run");
  sim::ClockLoopOptions opt;
  std::string scenario;
  uint64_t seed = 1;
  std::vector<std::string> robots{"flo", "joh"};
  m.app().add_option("--scenario", scenario, "scenario YAML (default config/scenarios/lab.yaml)");
  m.app().add_option("--seed", seed, "random seed (litter, people, noise, ODE)")->capture_default_str();
  m.app().add_option("--duration", opt.duration_s, "sim seconds to run (0 = until stopped)")->capture_default_str();
  m.app().add_option("--rtf", opt.rtf, "real-time factor outside lockstep (0 = unpaced)")->capture_default_str();
  m.app().add_option("--robots", robots, "robots to place (flo, joh)")->delimiter(',');
  m.app().add_option("--participants", opt.participants, "lockstep participants to wait for")->delimiter(',');
  return m.run(argc, argv, [&](pal::Unit& u) {
    opt.lockstep = u.options().lockstep;
    opt.tick_hz = u.params().get<double>("tick_hz", 100.0);
    opt.start_timeout_s = u.params().get<double>("start_timeout_s", 30.0);
    u.params().finish();
    sim::ClockLoop loop(u, opt);
    u.add_loop_stats([&loop] { return loop.stats(); });
    u.health().set_state("running");
    const auto res = loop.run([&](int64_t, int64_t) {});
    spdlog::info("ran {} ticks: {:.2f} sim s in {:.2f} wall s ({:.1f}x real time){}", res.ticks, res.sim_s,
                 res.wall_s, res.wall_s > 0 ? res.sim_s / res.wall_s : 0.0,
                 res.dropped.empty() ? "" : fmt::format(", dropped participants: {}", fmt::join(res.dropped, ",")));
    u.stop();
  });
}

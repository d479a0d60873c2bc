#pragma once
// The small framework every executable is built on (DESIGN.md, layer 2): the common
// command line, parameters from YAML, logging, the LCM node, the clock (wall or the
// sim's, in lockstep or not), periodic tasks and health. A unit's main() is:
//
//   int main(int argc, char** argv) {
//     pal::UnitMain m("flo", "Flo's controller");
//     std::string bus = "auto:vcan0";
//     m.app().add_option("--bus", bus, "CAN bus URL");
//     return m.run(argc, argv, [&](pal::Unit& u) { u.every(100, "control", ...); });
//   }
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "pal/core/clock.hpp"
#include "pal/core/params.hpp"
#include "pal/core/periodic.hpp"
#include "pal/lcm/node.hpp"
#include "pal/unit/health.hpp"

namespace pal {

class SimClock;
class WallClock;
class LockstepParticipant;

struct UnitOptions {
  std::string name;
  std::string config;            // YAML file; default config/<name>.yaml of the source tree
  std::vector<std::string> sets; // --set key=value
  std::string lcm_url = kDefaultLcmUrl;
  std::string clock = "wall";    // wall | sim
  bool lockstep = false;
  std::string log_dir;
  std::string log_level = "info";
  bool realtime = false;
  double health_hz = 1.0;
};

class Unit {
 public:
  Unit(UnitOptions opt);
  ~Unit();

  const UnitOptions& options() const { return opt_; }
  const std::string& name() const { return opt_.name; }
  Params& params() { return params_; }
  LcmNode& lcm() { return *lcm_; }
  const Clock& clock() const;
  HealthPublisher& health() { return *health_; }

  // A task at a fixed rate of the unit's clock (sim time when following the sim).
  void every(double rate_hz, std::string name, PeriodicTask::Fn fn);
  // Called once before the process exits (save learnt state here).
  void on_stop(std::function<void()> fn) { stop_fns_.push_back(std::move(fn)); }
  // Called after each sim tick's tasks, before its acknowledgement (sim clock only).
  void on_tick(std::function<void(int64_t tick, int64_t sim_utime)> fn) { tick_fns_.push_back(std::move(fn)); }
  // In lockstep, keeps the current tick from being acknowledged until release_tick():
  // for work that completes after the tick's tasks (a CAN reply to this tick's SYNC).
  // Outside lockstep both do nothing.
  void hold_tick();
  void release_tick();
  // Extra file descriptors the loop waits on, with their handlers (a CAN socket).
  void watch_fd(int fd, std::function<void()> on_readable) { fds_.push_back({fd, std::move(on_readable)}); }

  // Called after every wait of the loop (at least every 50 ms): for wall-clock timeouts.
  void on_poll(std::function<void()> fn) { poll_fns_.push_back(std::move(fn)); }
  bool lockstep() const { return opt_.lockstep; }

  // Asks the loop to end (as SIGINT does).
  void stop();
  bool stopping() const;

  // The loop; returns the process's exit code.
  int run();

  // For units with a loop of their own (the sim): publish health when it is due,
  // and run the stop hooks once at the end.
  void service_health();
  void finish_run();
  // An exception ended the run: HEALTH says "error" with it, and the stop hooks run.
  void fail(const std::string& what);
  void add_loop_stats(std::function<TaskStats()> fn) { extra_stats_ = std::move(fn); }

 private:
  void run_wall();
  void run_sim();
  // Waits up to timeout_ms on LCM, the stop signal and the watched fds; handles what is
  // ready. False when the wait timed out.
  bool wait_and_handle(int timeout_ms);
  void publish_health();

  UnitOptions opt_;
  Params params_;
  std::unique_ptr<LcmNode> lcm_;
  std::unique_ptr<WallClock> wall_;
  std::unique_ptr<SimClock> sim_;
  std::unique_ptr<LockstepParticipant> participant_;
  std::unique_ptr<HealthPublisher> health_;
  TaskSet tasks_;
  std::vector<std::function<void()>> stop_fns_;
  std::vector<std::function<void(int64_t, int64_t)>> tick_fns_;
  struct WatchedFd {
    int fd;
    std::function<void()> fn;
  };
  std::vector<WatchedFd> fds_;
  std::vector<std::function<void()>> poll_fns_;
  int64_t next_health_us_ = 0;
  int64_t last_health_us_ = 0;
  static constexpr int64_t kHealthChangeGapUs = 50'000;
  bool stop_ = false;
  bool finished_ = false;
  std::function<TaskStats()> extra_stats_;
};

// Parses the command line (common options plus the unit's own), handles --help and
// errors, builds the Unit, lets `setup` register its work, rejects unknown config keys,
// and runs. An exception becomes "<name>: error: ..." and exit status kRefusedStatus (2)
// when it comes before the run (a parameter, an argument, what setup could not open), and
// kFailedStatus (1) when it ends a run that had begun (the stop hooks have run).
inline constexpr int kRefusedStatus = 2;
inline constexpr int kFailedStatus = 1;
class UnitMain {
 public:
  UnitMain(std::string name, std::string description);
  CLI::App& app() { return app_; }
  int run(int argc, char** argv, const std::function<void(Unit&)>& setup);

 private:
  UnitOptions opt_;
  CLI::App app_;
};

// The source tree's config folder (for defaults).
std::string config_dir();

}  // namespace pal

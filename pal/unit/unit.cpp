#include "pal/unit/unit.hpp"

#include <filesystem>
#include <iostream>
#include <poll.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "pal/core/log.hpp"
#include "pal/posix/realtime.hpp"
#include "pal/posix/signals.hpp"
#include "pal/posix/wall_clock.hpp"
#include "pal/simtime/lockstep.hpp"
#include "pal/simtime/sim_clock.hpp"

#ifndef CLEANING_CONFIG_DIR
#define CLEANING_CONFIG_DIR "config"
#endif

namespace pal {

std::string config_dir() {
  if (const char* env = std::getenv("CLEANING_CONFIG_DIR")) return env;
  return CLEANING_CONFIG_DIR;
}

Unit::Unit(UnitOptions opt) : opt_(std::move(opt)) {
  if (opt_.clock != "wall" && opt_.clock != "sim")
    throw Error("--clock '{}': expected wall or sim", opt_.clock);
  if (opt_.lockstep && opt_.clock != "sim") opt_.clock = "sim";
  setup_logging(opt_.name, opt_.log_dir, opt_.log_level);
  if (opt_.config.empty()) {
    const std::string def = config_dir() + "/" + opt_.name + ".yaml";
    params_ = std::filesystem::exists(def) ? Params::load(def) : Params();
  } else {
    params_ = Params::load(opt_.config);
  }
  for (const auto& s : opt_.sets) params_.set_override(s);
  if (opt_.realtime) {
    const auto r = enter_realtime(50);
    if (r.fifo && r.locked) spdlog::info("real time: {}", r.message);
    else spdlog::warn("real time: {}", r.message);
  }
  lcm_ = std::make_unique<LcmNode>(opt_.lcm_url);
  wall_ = std::make_unique<WallClock>();
  if (opt_.clock == "sim") {
    sim_ = std::make_unique<SimClock>();
    participant_ = std::make_unique<LockstepParticipant>(*lcm_, opt_.name, opt_.lockstep, *sim_);
  }
  health_ = std::make_unique<HealthPublisher>(opt_.name, *lcm_);
  health_->add_counter("lcm_handler_errors", [this] { return static_cast<double>(lcm_->handler_errors()); });
  health_->add_counter("lcm_publish_errors", [this] { return static_cast<double>(lcm_->publish_errors()); });
  install_stop_signals();
  spdlog::info("{} starting: lcm {}, clock {}{}, pid {}", opt_.name, opt_.lcm_url, opt_.clock,
               opt_.lockstep ? " (lockstep)" : "", getpid());
}

Unit::~Unit() = default;

const Clock& Unit::clock() const {
  if (sim_) return *sim_;
  return *wall_;
}

void Unit::every(double rate_hz, std::string name, PeriodicTask::Fn fn) {
  tasks_.add(std::move(name), rate_hz, std::move(fn));
}

void Unit::stop() { stop_ = true; }

void Unit::hold_tick() {
  if (participant_) participant_->hold();
}

void Unit::release_tick() {
  if (participant_) participant_->release();
}

bool Unit::wait_and_handle(int timeout_ms) {
  std::vector<pollfd> fds{{lcm_->fileno(), POLLIN, 0}, {stop_fd(), POLLIN, 0}};
  for (const auto& w : fds_) fds.push_back({w.fd, POLLIN, 0});
  if (poll(fds.data(), fds.size(), timeout_ms) <= 0) return false;
  if (fds[0].revents & POLLIN) lcm_->drain();
  for (size_t i = 0; i < fds_.size(); ++i)
    if (fds[i + 2].revents & (POLLIN | POLLERR | POLLHUP)) fds_[i].fn();
  return true;
}
bool Unit::stopping() const { return stop_ || stop_requested(); }

void Unit::publish_health() {
  health_->publish(clock().now_us(), monotonic_us(), extra_stats_ ? extra_stats_() : tasks_.totals());
}

void Unit::service_health() {
  const int64_t now = wall_->now_us();
  const bool due = now >= next_health_us_;
  // A change of state is told soon, not up to a period later: a lockstep run may pass many
  // sim seconds in one wall second, and a state held for less would never be seen. At most
  // every kHealthChangeGapUs, so a flapping state is not a flood; the latest one still goes.
  const bool changed = health_->changed() && now >= last_health_us_ + kHealthChangeGapUs;
  if (!due && !changed) return;
  publish_health();
  last_health_us_ = now;
  if (due) next_health_us_ = now + static_cast<int64_t>(1e6 / opt_.health_hz);
}

void Unit::finish_run() {
  if (finished_) return;
  finished_ = true;
  if (health_->state() != "error")
    health_->set_state("stopping", stop_requested() ? "signal " + std::to_string(last_signal()) : "");
  for (auto& fn : stop_fns_) {
    try {
      fn();
    } catch (const std::exception& e) {
      spdlog::error("while stopping: {}", e.what());
    }
  }
  publish_health();
  if (participant_) participant_->leave();
  spdlog::info("{} stopped", opt_.name);
}

void Unit::fail(const std::string& what) {
  health_->set_state("error", what);
  finish_run();
}

int Unit::run() {
  if (health_->state() == "starting") health_->set_state("running");
  if (sim_) run_sim();
  else run_wall();
  finish_run();
  return 0;
}

void Unit::run_wall() {
  tasks_.start(wall_->now_us());
  auto elapsed = [] { return monotonic_us(); };
  while (!stopping()) {
    const int64_t now = wall_->now_us();
    tasks_.poll(now, elapsed);
    service_health();
    const int64_t next = std::min(tasks_.next_deadline_us(), next_health_us_);
    const int64_t wait_us = std::max<int64_t>(0, next - wall_->now_us());
    const int timeout_ms = static_cast<int>(std::min<int64_t>(wait_us / 1000, 100));
    wait_and_handle(timeout_ms);
    for (auto& fn : poll_fns_) fn();
    if (wait_us < 1000 && wait_us > 0) wall_->sleep_until(next);
  }
}

void Unit::run_sim() {
  auto elapsed = [] { return monotonic_us(); };
  bool started = false;
  participant_->on_tick([&](const cleaning::sim_clock_t& m) {
    if (!started) {
      tasks_.start(m.sim_utime);
      started = true;
    }
    tasks_.poll(m.sim_utime, elapsed);
    for (auto& fn : tick_fns_) fn(m.tick, m.sim_utime);
    if (m.stopping) stop_ = true;
  });
  // The last tick is finished like any other: a unit holding it (a drive waiting for its
  // master's SYNC, a master for the drives' answers) stays until it releases it, so what
  // that tick publishes is there in every run. A signal still stops at once.
  // The wall clock (registration, health) is read when a wait timed out or every few
  // wakes, not at each: in user-mode Linux every reading is a system call, and a lockstep
  // tick wakes a unit several times.
  int wakes = 0;
  bool idle = true;
  while (!stop_requested() && !(stop_ && !participant_->held())) {
    if (idle || ++wakes % 8 == 0) {
      if (!participant_->started()) participant_->keep_registered(monotonic_us());
      service_health();
    }
    idle = !wait_and_handle(poll_fns_.empty() ? 50 : 5);
    for (auto& fn : poll_fns_) fn();
  }
}

UnitMain::UnitMain(std::string name, std::string description) : app_(std::move(description), name) {
  opt_.name = std::move(name);
  app_.add_option("--name", opt_.name, "process name (health, logs, lockstep)")->capture_default_str();
  app_.add_option("-c,--config", opt_.config, "YAML parameter file (default: config/<name>.yaml)");
  app_.add_option("--set", opt_.sets, "override a parameter: KEY=VALUE (repeatable)");
  app_.add_option("--lcm-url", opt_.lcm_url, "LCM URL")->capture_default_str();
  app_.add_option("--clock", opt_.clock, "wall or sim")->capture_default_str()
      ->check(CLI::IsMember({"wall", "sim"}));
  app_.add_flag("--lockstep", opt_.lockstep, "follow the sim's clock in lockstep (implies --clock sim)");
  app_.add_option("--log-dir", opt_.log_dir, "also log to DIR/<name>.log");
  app_.add_option("--log-level", opt_.log_level, "trace, debug, info, warn, error")->capture_default_str();
  app_.add_flag("--realtime", opt_.realtime, "SCHED_FIFO and locked memory where allowed");
}

int UnitMain::run(int argc, char** argv, const std::function<void(Unit&)>& setup) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_.exit(e);
  }
  std::optional<Unit> unit;
  bool running = false;
  try {
    unit.emplace(opt_);
    setup(*unit);
    unit->params().finish();
    running = true;
    return unit->run();
  } catch (const std::exception& e) {
    std::cerr << opt_.name << ": error: " << e.what() << std::endl;
    spdlog::error("{}", e.what());
    if (!running) return kRefusedStatus;
    // It failed while running, not at its start: what it keeps (a learnt state) is saved as
    // at a stop, HEALTH says so, and the status is not the refusal's, so that a launcher
    // restarts it rather than take its configuration for wrong.
    try {
      unit->fail(e.what());
    } catch (const std::exception& again) {
      spdlog::error("while stopping after the failure: {}", again.what());
    }
    return kFailedStatus;
  }
}

}  // namespace pal

#include "robots/abba/core/realtime_runner.hpp"

#include "robots/abba/core/errors.hpp"

namespace abba {

RealtimeRunner::RealtimeRunner(Network& net, Options options) : net_(net), options_(options) {}

RealtimeRunner::~RealtimeRunner() { stop(); }

double RealtimeRunner::now_s() const {
  return time_offset_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RealtimeRunner::start() {
  if (running_.exchange(true)) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    time_offset_s_ = net_.now_s();
  }
  start_ = std::chrono::steady_clock::now();
  control_ = std::thread([this] { control_loop(); });
  spread_ = std::thread([this] { spread_loop(); });
}

void RealtimeRunner::stop() {
  if (!running_.exchange(false)) return;
  if (control_.joinable()) control_.join();
  if (spread_.joinable()) spread_.join();
}

void RealtimeRunner::control_loop() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / options_.control_hz));
  auto next = clock::now();
  while (running_.load()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      net_.update_conditions(now_s());
      net_.iterate_active();
    }
    control_ticks_.fetch_add(1);
    next += period;
    const auto now = clock::now();
    if (next < now) next = now;  // fell behind: do not try to catch up with a burst
    std::this_thread::sleep_until(next);
  }
}

void RealtimeRunner::spread_loop() {
  using clock = std::chrono::steady_clock;
  const bool limited = options_.max_spread_hz > 0.0;
  const auto period = limited ? std::chrono::duration_cast<clock::duration>(
                                    std::chrono::duration<double>(1.0 / options_.max_spread_hz))
                              : clock::duration::zero();
  auto next = clock::now();
  while (running_.load()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      net_.spread_step();
      net_.select();
    }
    spread_steps_.fetch_add(1);
    if (limited) {
      next += period;
      const auto now = clock::now();
      if (next < now) next = now;
      std::this_thread::sleep_until(next);
    } else {
      std::this_thread::yield();
    }
  }
}

void RealtimeRunner::snapshot(Snapshot& out) {
  std::lock_guard<std::mutex> lock(mu_);
  net_.snapshot(out);
}

void RealtimeRunner::manual_activate(const std::string& cm, double duration_s) {
  std::lock_guard<std::mutex> lock(mu_);
  const CmId id = net_.cm_id(cm);
  if (id == kNone) throw ConfigError("target", "undefined CM '" + cm + "'");
  net_.manual_activate(id, duration_s);
}

void RealtimeRunner::set_goal(const std::string& literal, GoalKind kind) {
  std::lock_guard<std::mutex> lock(mu_);
  net_.set_goal(net_.parse_literal(literal), kind);
}

bool RealtimeRunner::drop_goal(const std::string& literal) {
  std::lock_guard<std::mutex> lock(mu_);
  return net_.drop_goal(net_.parse_literal(literal));
}

}  // namespace abba

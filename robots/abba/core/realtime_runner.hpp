#pragma once
// Real-time mode (spec "Timing"): FD updates and the active CM's iteration at a fixed
// rate (100 Hz) in one thread, spreading and selection as fast as allowed in another.
// Everything else reaches the network through with_network(), under the same lock.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <thread>

#include "robots/abba/core/network.hpp"

namespace abba {

class RealtimeRunner {
 public:
  struct Options {
    double control_hz = 100.0;
    double max_spread_hz = 0.0;  // 0: as fast as the CPU allows (yielding between steps)
  };
  explicit RealtimeRunner(Network& net) : RealtimeRunner(net, Options{}) {}
  RealtimeRunner(Network& net, Options options);
  ~RealtimeRunner();
  RealtimeRunner(const RealtimeRunner&) = delete;
  RealtimeRunner& operator=(const RealtimeRunner&) = delete;

  void start();
  void stop();  // joins both threads; idempotent
  bool running() const { return running_.load(); }

  template <class F>
  decltype(auto) with_network(F&& f) {
    std::lock_guard<std::mutex> lock(mu_);
    return f(net_);
  }
  void snapshot(Snapshot& out);
  void manual_activate(const std::string& cm, double duration_s);  // throws if unknown
  void set_goal(const std::string& literal, GoalKind kind);
  bool drop_goal(const std::string& literal);

  std::uint64_t control_ticks() const { return control_ticks_.load(); }
  std::uint64_t spread_steps() const { return spread_steps_.load(); }

 private:
  void control_loop();
  void spread_loop();
  double now_s() const;

  Network& net_;
  Options options_;
  std::mutex mu_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> control_ticks_{0}, spread_steps_{0};
  std::chrono::steady_clock::time_point start_;
  double time_offset_s_ = 0.0;  // so that network time continues from where it was
  std::thread control_, spread_;
};

}  // namespace abba

#pragma once
// A robot controller in miniature for the tests: a Unit following a sim clock in
// lockstep (driven by the test, so every run is the same), a network from
// config/networks ticked by a unit task at 1/tick_s, and the NetworkNode under test.
// The test thread is the sim: it ticks the clock, sends commands and listens to states.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "cleaning/abba_command_t.hpp"
#include "cleaning/abba_state_t.hpp"
#include "pal/lcm/node.hpp"
#include "pal/simtime/lockstep.hpp"
#include "pal/unit/unit.hpp"
#include "robots/abba/core/network.hpp"
#include "robots/abba/io/network_yaml.hpp"
#include "robots/abba/lcm/network_node.hpp"

namespace abba::lcm::test {

inline const Registry& registry() {
  static const Registry r = Registry::with_builtins();
  return r;
}

inline std::string network_path(const std::string& rel) {
  return std::string(CLEANING_SOURCE_DIR) + "/config/networks/" + rel;
}

inline std::unique_ptr<Network> load(const std::string& rel) { return io::load_network_file(network_path(rel), registry()); }

// A fresh scratch folder per test.
inline std::string scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::path(CLEANING_BINARY_DIR) / "tests" / "abba_lcm_scratch" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline pal::UnitOptions lockstep_options(const std::string& name) {
  pal::UnitOptions o;
  o.name = name;
  o.lockstep = true;
  o.log_level = "warn";
  return o;
}

class Robot {
 public:
  static constexpr int64_t kSimTickUs = 100000;  // the sim's tick, 100 ms

  Robot(const std::string& name, NodeOptions opt, const std::string& network = "flo_sweep_dump.yaml")
      : net(load(network)), unit(lockstep_options(name)) {
    node = std::make_unique<NetworkNode>(unit, *net, registry(), std::move(opt));
    record();
    unit.every(1.0 / net->params().tick_s, "abba_tick", [this](int64_t) {
      net->tick();
      record();
    });
    watcher.subscribe<cleaning::abba_state_t>(state_channel_name(), [this](const cleaning::abba_state_t& m, const std::string&, int64_t) {
      states.push_back(m);
    });
    thread = std::thread([this] { unit.run(); });
    coordinator = std::make_unique<pal::LockstepCoordinator>(sim, pal::LockstepCoordinator::Options{{name}, 0.2, 5.0, 5.0});
    started = coordinator->wait_for_participants([] { return false; });
  }
  ~Robot() { stop(); }

  std::string state_channel_name() const { return "ABBA_STATE_" + upper(node->options().robot); }
  std::string command_channel_name() const { return "ABBA_COMMAND_" + upper(node->options().robot); }

  // Sim ticks until the sim clock reads t_us (inclusive); the unit's tasks due then have run.
  void run_to(int64_t t_us, bool stopping = false) {
    while (next_tick_ * kSimTickUs <= t_us) {
      cleaning::sim_clock_t m{};
      m.tick = next_tick_;
      m.sim_utime = next_tick_ * kSimTickUs;
      m.tick_utime = kSimTickUs;
      m.lockstep = true;
      m.stopping = stopping && next_tick_ * kSimTickUs >= t_us;
      ASSERT_TRUE(coordinator->tick(m, [] { return false; })) << "tick " << next_tick_;
      ++next_tick_;
      watcher.drain();
    }
  }
  int64_t now_us() const { return (next_tick_ - 1) * kSimTickUs; }

  // The unit's states travel on their own socket, so the coordinator's ack can come first
  // (CI, stop 15: a drain right after tick 0 found none). Waits up to 5 s for n states.
  bool wait_for_states(std::size_t n) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (states.size() < n && std::chrono::steady_clock::now() < until) watcher.handle(20);
    return states.size() >= n;
  }

  // Sends a command and waits until the unit has handled it.
  void command(cleaning::abba_command_t c) {
    const int64_t before = node->commands();
    sim.publish(command_channel_name(), c);
    for (int i = 0; i < 2000 && node->commands() == before; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_EQ(node->commands(), before + 1) << "command not handled";
  }

  // The last tick tells the unit to stop; its stop hooks run before this returns.
  void stop() {
    if (stopped_) return;
    stopped_ = true;
    if (started) run_to(next_tick_ * kSimTickUs, true);
    else unit.stop();
    thread.join();
    // What the unit published is all on its way: take it until the wire has been quiet for
    // 200 ms (a fixed 20 tries lost the last states on a loaded machine: 28 of 32).
    for (int i = 0; i < 1000 && watcher.handle(200); ++i) {
    }
  }

  // Snapshot of the network after each tick, by spreading step (written by the unit thread).
  std::map<std::uint64_t, Snapshot> recorded() {
    std::lock_guard<std::mutex> l(mu_);
    return recorded_;
  }

  std::unique_ptr<Network> net;
  pal::Unit unit;
  std::unique_ptr<NetworkNode> node;
  pal::LcmNode sim;
  pal::LcmNode watcher;
  std::vector<cleaning::abba_state_t> states;
  std::thread thread;
  std::unique_ptr<pal::LockstepCoordinator> coordinator;
  bool started = false;

 private:
  static std::string upper(std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return s;
  }
  void record() {
    Snapshot s;
    net->snapshot(s);
    std::lock_guard<std::mutex> l(mu_);
    recorded_[s.step] = std::move(s);
  }
  std::mutex mu_;
  std::map<std::uint64_t, Snapshot> recorded_;
  int64_t next_tick_ = 0;
  bool stopped_ = false;
};

inline cleaning::abba_command_t command(const std::string& robot, int8_t op, const std::string& target,
                                        double duration_s = 0.0, bool permanent = false) {
  cleaning::abba_command_t c{};
  c.robot = robot;
  c.op = op;
  c.target = target;
  c.duration_s = duration_s;
  c.permanent = permanent;
  return c;
}

}  // namespace abba::lcm::test

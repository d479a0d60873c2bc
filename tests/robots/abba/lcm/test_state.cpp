// ABBA_STATE_<ROBOT>: published at 10 Hz of the unit's clock, each message the network's
// state at that moment, number for number.
#include <gtest/gtest.h>

#include "harness.hpp"
#include "robots/abba/lcm/state_message.hpp"

namespace abba::lcm::test {
namespace {

NodeOptions flo() {
  NodeOptions o;
  o.robot = "flo";
  return o;
}

TEST(AbbaLcmState, ChannelNames) {
  EXPECT_EQ(state_channel("flo"), "ABBA_STATE_FLO");
  EXPECT_EQ(command_channel("joh"), "ABBA_COMMAND_JOH");
}

TEST(AbbaLcmState, TenHertzOnTheSimClockWithTheNetworksNumbers) {
  Robot r("abba_state_unit", flo());
  ASSERT_TRUE(r.started);
  r.run_to(3'000'000);  // 3 s of sim time
  r.stop();
  // 10 Hz from sim time 0 to 3 s inclusive, and the stop tick's at 3.1 s: 32 messages,
  // 100 ms apart exactly.
  ASSERT_EQ(r.states.size(), 32u);
  const auto rec = r.recorded();
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const auto& m = r.states[k];
    SCOPED_TRACE("message " + std::to_string(k));
    EXPECT_EQ(m.utime, static_cast<int64_t>(k) * 100000);
    EXPECT_EQ(m.robot, "flo");
    // The state task runs before the network's tick at the same instant: k ticks done.
    EXPECT_EQ(m.step, static_cast<int64_t>(k));
    ASSERT_TRUE(rec.count(static_cast<std::uint64_t>(m.step)));
    const Snapshot& s = rec.at(static_cast<std::uint64_t>(m.step));
    EXPECT_EQ(m.theta, s.theta);
    EXPECT_EQ(m.active, s.active);
    ASSERT_EQ(m.n_cm, 4);
    EXPECT_EQ(m.cm, s.cm);
    EXPECT_EQ(m.activation, s.activation);
    ASSERT_EQ(m.ready.size(), s.ready.size());
    for (std::size_t i = 0; i < s.ready.size(); ++i) EXPECT_EQ(m.ready[i] != 0, s.ready[i] != 0);
    EXPECT_EQ(m.fd, s.fd);
    EXPECT_EQ(m.confidence, s.confidence);
    ASSERT_EQ(m.n_corr, static_cast<int32_t>(s.corr.size()));
    for (std::size_t i = 0; i < s.corr.size(); ++i) {
      EXPECT_EQ(m.corr_cm[i], s.corr[i].cm);
      EXPECT_EQ(m.corr_fd[i], s.corr[i].fd);
      EXPECT_EQ(m.corr[i], s.corr[i].w);
      EXPECT_NE(m.corr[i], 0.0);
    }
    EXPECT_EQ(m.goals, std::vector<std::string>{"Cleaning (permanent)"});
  }

  // The first message, before any tick, against the declaration in flo_sweep_dump.yaml.
  const auto& m0 = r.states.front();
  EXPECT_EQ(m0.cm, (std::vector<std::string>{"Follow", "DumpLitter", "ReverseTurn", "Stop"}));
  EXPECT_EQ(m0.fd, (std::vector<std::string>{"ObstacleOnLeft", "FrontHit", "Timer", "Cleaning"}));
  EXPECT_EQ(m0.theta, 45.0);
  EXPECT_EQ(m0.active, "");
  EXPECT_EQ(m0.activation, (std::vector<double>{0, 0, 0, 0}));
  EXPECT_EQ(m0.confidence, (std::vector<double>{1.0, 0.0, 0.0, 0.0}));
  // In the initial conditions only Follow's preconditions hold.
  EXPECT_EQ(m0.ready, (std::vector<int8_t>{1, 0, 0, 0}));
  // The designer's priors, every one of them non-zero (7 in the file).
  std::map<std::pair<std::string, std::string>, double> corr;
  for (int i = 0; i < m0.n_corr; ++i) corr[{m0.cm[m0.corr_cm[i]], m0.fd[m0.corr_fd[i]]}] = m0.corr[i];
  const std::map<std::pair<std::string, std::string>, double> priors{
      {{"Follow", "Timer"}, 0.8},          {{"Follow", "Cleaning"}, 0.5},      {{"DumpLitter", "Timer"}, -1.0},
      {{"DumpLitter", "ObstacleOnLeft"}, -0.8}, {{"DumpLitter", "Cleaning"}, 0.5}, {{"ReverseTurn", "ObstacleOnLeft"}, 0.9},
      {{"Stop", "FrontHit"}, -0.9}};
  EXPECT_EQ(corr, priors);

  // Follow is selected on the first tick and stays active (Timer has not expired by 3 s).
  EXPECT_EQ(r.states[1].active, "Follow");
  EXPECT_EQ(r.states.back().active, "Follow");
  EXPECT_GT(r.states.back().activation[0], 0.0);
  EXPECT_EQ(r.node->published(), 32);
}

TEST(AbbaLcmState, TenHertzOnTheWallClock) {
  pal::UnitOptions o;
  o.name = "abba_state_wall";
  o.log_level = "warn";
  pal::Unit u(o);
  auto net = load("flo_sweep_dump.yaml");
  NetworkNode node(u, *net, registry(), flo());
  int ticks = 0;
  u.every(10.0, "abba_tick", [&](int64_t) {
    net->tick();
    if (++ticks == 21) u.stop();  // 2 s from the first tick
  });
  pal::LcmNode watcher;
  std::vector<int64_t> recv;
  watcher.subscribe<cleaning::abba_state_t>("ABBA_STATE_FLO", [&](const cleaning::abba_state_t&, const std::string&, int64_t t) {
    recv.push_back(t);
  });
  std::thread th([&] { u.run(); });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (node.published() < 21 && std::chrono::steady_clock::now() < until) watcher.handle(20);
  th.join();
  for (int i = 0; i < 1000 && watcher.handle(200); ++i) {  // the rest, until the wire is quiet
  }
  ASSERT_GE(recv.size(), 20u);
  const double mean_s = static_cast<double>(recv.back() - recv.front()) * 1e-6 / static_cast<double>(recv.size() - 1);
  EXPECT_NEAR(mean_s, 0.1, 0.01) << recv.size() << " messages";
}

}  // namespace
}  // namespace abba::lcm::test

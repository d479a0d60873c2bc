// Change while running: CMs, FDs, preconditions and goals added and removed between ticks
// with stable indices; markers rebound; the observer/command API (snapshot, manual
// activation, goals); the real-time runner.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "robots/abba/core/errors.hpp"
#include "robots/abba/core/realtime_runner.hpp"
#include "tests/robots/abba/helpers.hpp"

namespace abba {
namespace {

using test::cm;
using test::fd;

const char* kChain = R"(
params: {tick_s: 0.01}
fds:
  - {name: AtA, init: 1}
  - {name: AtB}
  - {name: AtC}
cms:
  - {name: AB, pre: [AtA], corr: {AtB: 0.9, AtA: -0.9}, effects: {AtB: 1, AtA: 0}, duration: 2}
  - {name: BC, pre: [AtB], corr: {AtC: 0.9, AtB: -0.9}, effects: {AtC: 1, AtB: 0}, duration: 2}
goals:
  - {cond: AtC, kind: once}
)";

TEST(Runtime, AddAndRemoveWhileRunningKeepsIndicesStable) {
  auto net = test::load(kChain);
  const CmId ab = net->cm_id("AB"), bc = net->cm_id("BC");
  for (int i = 0; i < 3; ++i) net->tick();
  const double a_bc = net->activation(bc);
  // A new FD and a CM that needs it; existing ids and activations are untouched.
  const FdId atd = test::fd(*net, "AtD", 0.0);
  CmSpec cd;
  cd.name = "CD";
  cd.pre = {"AtC"};
  cd.corr = {{"AtD", 0.9}};
  const Registry reg = Registry::with_builtins();
  const CmId cdi = net->add_cm(cd, reg);
  EXPECT_EQ(net->cm_id("AB"), ab);
  EXPECT_EQ(net->cm_id("BC"), bc);
  EXPECT_EQ(cdi, 2u);
  EXPECT_EQ(net->activation(bc), a_bc);
  // The new CM is a successor of BC (BC is correlated with AtC, CD's precondition).
  bool found = false;
  for (const Link& l : net->successor_links()) found = found || (l.from == bc && l.to == cdi);
  EXPECT_TRUE(found);
  net->set_goal(Literal{Literal::Ref::Fd, atd, false}, GoalKind::Once);
  // Remove AB (the first CM): BC and CD keep their ids; the name is free.
  net->remove_cm(ab);
  EXPECT_FALSE(net->cm_alive(ab));
  EXPECT_EQ(net->cm_id("AB"), kNone);
  EXPECT_EQ(net->cm_id("CD"), cdi);
  EXPECT_EQ(net->cm_count(), 2u);
  for (int i = 0; i < 3; ++i) net->tick();
  double sum = 0.0;
  for (CmId m : {bc, cdi}) sum += net->activation(m);
  EXPECT_NEAR(sum, 2 * 20.0, 1e-9);  // normalised over the live CMs only
  EXPECT_EQ(net->activation(ab), 0.0);
  // Preconditions can be added and removed too.
  net->add_precondition(cdi, net->parse_literal("!AtA"));
  EXPECT_EQ(net->preconditions(cdi).size(), 2u);
  EXPECT_TRUE(net->remove_precondition(cdi, net->parse_literal("!AtA")));
  EXPECT_FALSE(net->remove_precondition(cdi, net->parse_literal("!AtA")));
}

TEST(Runtime, RemovingTheActiveCmDeactivatesAndLearns) {
  auto net = test::load(kChain);
  net->manual_activate(net->cm_id("AB"), 1.0);
  ASSERT_EQ(net->active(), net->cm_id("AB"));
  const CmId ab = net->cm_id("AB");
  net->remove_cm(ab);
  EXPECT_EQ(net->active(), kNone);
  EXPECT_FALSE(net->manual_active());
  net->tick();  // the network runs on without it
}

TEST(Runtime, RemovingAnFdRemovesWhatNamesIt) {
  auto net = test::load(kChain);
  const FdId atb = net->fd_id("AtB");
  net->remove_fd(atb);
  EXPECT_TRUE(net->preconditions(net->cm_id("BC")).empty());
  EXPECT_EQ(net->correlation(net->cm_id("AB"), atb), 0.0);
  EXPECT_TRUE(net->successor_links().empty());  // AB -> BC was defined by AtB
  for (int i = 0; i < 3; ++i) net->tick();
}

TEST(Runtime, ChainReachesItsGoalAndDropsIt) {
  auto net = test::load(kChain);
  std::vector<std::string> seq;
  for (int i = 0; i < 100 && !net->goals().empty(); ++i) {
    net->tick();
    if (net->active() != kNone && (seq.empty() || seq.back() != net->cm_name(net->active()))) {
      seq.push_back(net->cm_name(net->active()));
    }
  }
  EXPECT_TRUE(net->goals().empty());
  EXPECT_EQ(seq, (std::vector<std::string>{"AB", "BC"}));
}

TEST(Runtime, MarkerRebindingRederivesLinksAndReadiness) {
  auto net = test::load(R"(
fds:
  - {name: LocA, init: 0}
  - {name: LocB, init: 1}
markers:
  - {name: Target, fd: LocA}
cms:
  - {name: GoA, corr: {LocA: 0.9}}
  - {name: GoB, corr: {LocB: 0.9}}
  - {name: AtTarget, pre: [Target]}
goals:
  - {cond: Target, kind: permanent}
)");
  const CmId go_a = net->cm_id("GoA"), go_b = net->cm_id("GoB"), at = net->cm_id("AtTarget");
  net->tick();
  // Dp[GoA] = 1: AtTarget's precondition and the goal share the literal LocA.
  EXPECT_EQ(net->divisors(go_a).dp, 1);
  EXPECT_NEAR(net->input(go_a, kGoal), 0.9 * 70 / 1 / 1, 1e-12);
  EXPECT_EQ(net->input(go_b, kGoal), 0.0);
  EXPECT_FALSE(net->ready(at));
  ASSERT_EQ(net->successor_links().size(), 1u);
  EXPECT_EQ(net->successor_links()[0].from, go_a);
  // Rebind: the goal now names LocB, which holds; AtTarget becomes ready.
  net->bind_marker(net->marker_id("Target"), net->fd_id("LocB"));
  net->tick();
  EXPECT_EQ(net->input(go_a, kGoal), 0.0);
  EXPECT_EQ(net->input(go_b, kGoal), 0.0);  // the goal LocB holds: no goal activation
  EXPECT_TRUE(net->ready(at));
  ASSERT_EQ(net->successor_links().size(), 1u);
  EXPECT_EQ(net->successor_links()[0].from, go_b);
  // Unbound: the CM cannot be ready and the goal injects nothing.
  net->bind_marker(net->marker_id("Target"), kNone);
  net->tick();
  EXPECT_FALSE(net->ready(at));
  EXPECT_TRUE(net->successor_links().empty());
}

TEST(Introspection, SnapshotCarriesTheState) {
  auto net = test::load(kChain);
  for (int i = 0; i < 2; ++i) net->tick();
  Snapshot s;
  net->snapshot(s);
  EXPECT_EQ(s.tick, 2u);
  EXPECT_EQ(s.step, 2u);
  EXPECT_EQ(s.theta, net->theta());
  EXPECT_EQ(s.cm, (std::vector<std::string>{"AB", "BC"}));
  EXPECT_EQ(s.fd, (std::vector<std::string>{"AtA", "AtB", "AtC"}));
  EXPECT_EQ(s.activation[1], net->activation(1));
  EXPECT_EQ(s.ready[0], 1);
  EXPECT_EQ(s.ready[1], 0);
  EXPECT_EQ(s.inputs[0][kSituation], net->input(0, kSituation));
  EXPECT_EQ(s.confidence[0], 1.0);
  EXPECT_EQ(s.goals, (std::vector<std::string>{"AtC"}));
  ASSERT_EQ(s.corr.size(), 4u);
  EXPECT_EQ(s.corr[0].cm, 0);
  EXPECT_EQ(s.corr[0].fd, 0);
  EXPECT_EQ(s.corr[0].w, -0.9);
  EXPECT_EQ(s.active, net->active() == kNone ? "" : net->cm_name(net->active()));
}

TEST(Commands, ManualActivationOverridesSelectionForItsDuration) {
  auto net = test::load(kChain);
  const CmId bc = net->cm_id("BC");
  net->manual_activate(bc, 0.05);  // 5 ticks of 10 ms; BC is not even ready
  for (int i = 0; i < 4; ++i) {
    net->tick();
    EXPECT_EQ(net->active(), bc) << "tick " << i;
    EXPECT_TRUE(net->manual_active());
  }
  for (int i = 0; i < 3; ++i) net->tick();
  EXPECT_FALSE(net->manual_active());
  EXPECT_NE(net->active(), bc);  // not ready: normal selection dropped it
}

TEST(Commands, SetAndDropGoals) {
  auto net = test::load(kChain);
  net->set_goal(net->parse_literal("!AtA"), GoalKind::Permanent);
  ASSERT_EQ(net->goals().size(), 2u);
  net->set_goal(net->parse_literal("!AtA"), GoalKind::Once);  // same literal: kind replaced
  ASSERT_EQ(net->goals().size(), 2u);
  EXPECT_EQ(net->goals()[1].kind, GoalKind::Once);
  EXPECT_TRUE(net->drop_goal(net->parse_literal("AtC")));
  EXPECT_FALSE(net->drop_goal(net->parse_literal("AtC")));
  net->tick();
  // AB undoes AtA: with the goal !AtA it is goal-activated.
  EXPECT_GT(net->input(net->cm_id("AB"), kGoal), 0.0);
  EXPECT_THROW(net->parse_literal("Nowhere"), ConfigError);
}

TEST(RealTime, RunsBothLoopsAndObeysCommandsFromAnotherThread) {
  auto net = test::load(kChain);
  RealtimeRunner::Options opt;
  opt.control_hz = 100.0;
  opt.max_spread_hz = 2000.0;  // bounded, so the test does not take a whole core
  RealtimeRunner runner(*net, opt);
  runner.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Snapshot s;
  runner.snapshot(s);
  EXPECT_GT(runner.control_ticks(), 10u);
  EXPECT_GT(runner.spread_steps(), runner.control_ticks());
  // The chain runs to its goal in real time: AB then BC, each 2 control ticks.
  EXPECT_TRUE(s.goals.empty());
  runner.with_network([](Network& n) {
    n.set_fd_value(n.fd_id("AtA"), 1.0);
    n.set_fd_value(n.fd_id("AtC"), 0.0);
  });
  runner.set_goal("AtC", GoalKind::Once);
  runner.manual_activate("BC", 0.2);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  runner.snapshot(s);
  EXPECT_EQ(s.active, "BC");
  EXPECT_THROW(runner.manual_activate("Nope", 1.0), ConfigError);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  runner.snapshot(s);
  EXPECT_TRUE(s.goals.empty());  // reached again once the manual activation ended
  runner.stop();
  EXPECT_FALSE(runner.running());
}

}  // namespace
}  // namespace abba

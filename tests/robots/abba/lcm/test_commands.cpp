// ABBA_COMMAND_<ROBOT>: manual activation for a time, goals set and dropped, saving; bad
// commands refused, logged and counted, never fatal.
#include <gtest/gtest.h>

#include <cmath>

#include "cleaning/health_t.hpp"
#include "harness.hpp"
#include "twin.hpp"

namespace abba::lcm::test {
namespace {

using C = cleaning::abba_command_t;

NodeOptions flo() {
  NodeOptions o;
  o.robot = "flo";
  return o;
}

// Every state message equals the twin's network at the message's step.
void expect_matches(Twin& twin, const std::vector<cleaning::abba_state_t>& states) {
  for (const auto& m : states) {
    SCOPED_TRACE("step " + std::to_string(m.step));
    const Snapshot& s = twin.at_step(static_cast<std::uint64_t>(m.step));
    EXPECT_EQ(m.active, s.active);
    EXPECT_EQ(m.theta, s.theta);
    EXPECT_EQ(m.activation, s.activation);
    EXPECT_EQ(m.confidence, s.confidence);
    EXPECT_EQ(m.goals, s.goals);
  }
}

TEST(AbbaLcmCommand, ManualActivationHoldsTheCmForItsDuration) {
  Robot r("abba_cmd_activate", flo());
  ASSERT_TRUE(r.started);
  r.run_to(1'000'000);
  const std::uint64_t step = r.net->steps();  // 11: ticks at 0, 0.1, ..., 1.0 s
  const double t_cmd = r.net->now_s();
  // ReverseTurn is not ready (ObstacleOnLeft holds): the GUI activates it anyway.
  r.command(command("flo", C::OP_ACTIVATE, "ReverseTurn", 1.05));
  EXPECT_EQ(r.node->bad_commands(), 0);
  r.run_to(3'000'000);
  r.stop();

  // Which states show ReverseTurn: from the command to 1.05 s of network time later.
  const double tick_s = r.net->params().tick_s;
  int shown = 0;
  for (const auto& m : r.states) {
    if (m.active != "ReverseTurn") continue;
    ++shown;
    // The network time of the last tick before this state: (step-1)*tick_s.
    const double t = static_cast<double>(m.step - 1) * tick_s;
    EXPECT_GE(m.step, static_cast<int64_t>(step));
    EXPECT_LT(t, t_cmd + 1.05) << "step " << m.step;
  }
  // The command's own instant plus the ticks at t_cmd+0.1 ... t_cmd+1.0: 11 states.
  EXPECT_EQ(shown, 11);
  // Before and after, the network's own choice: Follow.
  EXPECT_EQ(r.states[10].active, "Follow");
  EXPECT_EQ(r.states.back().active, "Follow");

  Twin twin;
  twin.at(step, [](Network& n) { n.manual_activate(n.cm_id("ReverseTurn"), 1.05); });
  expect_matches(twin, r.states);
}

TEST(AbbaLcmCommand, GoalsSetAndDroppedChangeTheActivations) {
  Robot r("abba_cmd_goals", flo());
  ASSERT_TRUE(r.started);
  r.run_to(1'000'000);
  const std::uint64_t drop_step = r.net->steps();
  r.command(command("flo", C::OP_DROP_GOAL, "Cleaning"));
  r.run_to(2'000'000);
  const std::uint64_t set_step = r.net->steps();
  r.command(command("flo", C::OP_SET_GOAL, "Cleaning", 0.0, true));
  r.command(command("flo", C::OP_SET_GOAL, "FrontHit", 0.0, false));
  r.command(command("flo", C::OP_SET_GOAL, "!FrontHit", 0.0, false));
  r.run_to(3'000'000);
  r.stop();
  EXPECT_EQ(r.node->bad_commands(), 0);

  // The goals each state reports.
  for (const auto& m : r.states) {
    const auto s = static_cast<std::uint64_t>(m.step);
    if (s < drop_step) EXPECT_EQ(m.goals, std::vector<std::string>{"Cleaning (permanent)"});
    else if (s < set_step) EXPECT_TRUE(m.goals.empty()) << "step " << s;
    // "!FrontHit" holds already: a once-only goal, it is dropped as achieved at the next
    // tick; "FrontHit" never holds in this world and stays.
    else if (s == set_step)
      EXPECT_EQ(m.goals, (std::vector<std::string>{"Cleaning (permanent)", "FrontHit", "!FrontHit"}));
    else EXPECT_EQ(m.goals, (std::vector<std::string>{"Cleaning (permanent)", "FrontHit"})) << "step " << s;
  }

  // The activations are those of the same changes made through the API...
  Twin twin;
  twin.at(drop_step, [](Network& n) { n.drop_goal(n.parse_literal("Cleaning")); });
  twin.at(set_step, [](Network& n) {
    n.set_goal(n.parse_literal("Cleaning"), GoalKind::Permanent);
    n.set_goal(n.parse_literal("FrontHit"), GoalKind::Once);
    n.set_goal(n.parse_literal("!FrontHit"), GoalKind::Once);
  });
  expect_matches(twin, r.states);

  // ... and not those of the unchanged network: without its goal, Follow (correlated 0.5
  // with Cleaning) gets less activation than with it.
  Twin control;
  int lower = 0, checked = 0;
  for (const auto& m : r.states) {
    const auto s = static_cast<std::uint64_t>(m.step);
    if (s <= drop_step || s >= set_step) continue;
    ++checked;
    if (m.activation[0] < control.at_step(s).activation[0]) ++lower;
  }
  EXPECT_EQ(checked, 9);
  EXPECT_EQ(lower, checked);
}

TEST(AbbaLcmCommand, BadCommandsAreRefusedCountedAndHarmless) {
  Robot r("abba_cmd_bad", flo());
  ASSERT_TRUE(r.started);
  std::vector<cleaning::health_t> health;
  r.watcher.subscribe<cleaning::health_t>("HEALTH", [&](const cleaning::health_t& m, const std::string&, int64_t) {
    if (m.name == "abba_cmd_bad") health.push_back(m);
  });
  r.run_to(500'000);
  const std::vector<C> bad{
      command("joh", C::OP_ACTIVATE, "Follow", 1.0),        // another robot's
      command("flo", C::OP_ACTIVATE, "Fly", 1.0),           // no such CM
      command("flo", C::OP_ACTIVATE, "ReverseTurn", -1.0),  // negative duration
      command("flo", C::OP_ACTIVATE, "ReverseTurn", std::nan("")),
      command("flo", C::OP_SET_GOAL, "!Nope", 0.0, true),  // no such FD
      command("flo", C::OP_DROP_GOAL, "FrontHit"),          // not a goal
      command("flo", C::OP_DROP_GOAL, "Nope"),
      command("flo", 9, "Follow"),                          // no such op
      command("flo", C::OP_SAVE, ""),                       // no learnt-state file configured
  };
  for (const auto& c : bad) r.command(c);
  EXPECT_EQ(r.node->commands(), 9);
  EXPECT_EQ(r.node->bad_commands(), 9);
  r.run_to(1'000'000);
  r.stop();
  // The network went on as if nothing had been sent.
  Twin twin;
  expect_matches(twin, r.states);
  EXPECT_EQ(r.states.size(), 12u);  // 0 to 1 s, and the stop tick's at 1.1 s
  // The count is in the unit's HEALTH (the last one, published at stop).
  ASSERT_FALSE(health.empty());
  const auto& h = health.back();
  bool found = false;
  for (int i = 0; i < h.n_counters; ++i) {
    if (h.counter_names[i] == "abba.bad_commands") {
      found = true;
      EXPECT_EQ(h.counter_values[i], 9.0);
    }
  }
  EXPECT_TRUE(found);
}

TEST(AbbaLcmCommand, RefusalsSayWhatAndWhere) {
  pal::UnitOptions o;
  o.name = "abba_cmd_msgs";
  o.log_level = "off";
  pal::Unit u(o);
  auto net = load("flo_sweep_dump.yaml");
  NetworkNode node(u, *net, registry(), flo());
  auto why = [&](const C& c) { return node.apply(c); };
  EXPECT_EQ(why(command("joh", C::OP_ACTIVATE, "Follow", 1.0)), "field 'robot': 'joh' is not this robot ('flo')");
  EXPECT_EQ(why(command("flo", C::OP_ACTIVATE, "Fly", 1.0)), "field 'target': no CM named 'Fly'");
  EXPECT_EQ(why(command("flo", C::OP_ACTIVATE, "Follow", -2.0)),
            "field 'duration_s': must be a positive number of seconds, got -2.000000");
  EXPECT_NE(why(command("flo", C::OP_SET_GOAL, "!Nope")).find("field 'target'"), std::string::npos);
  EXPECT_NE(why(command("flo", C::OP_SET_GOAL, "!Nope")).find("Nope"), std::string::npos);
  EXPECT_EQ(why(command("flo", C::OP_DROP_GOAL, "FrontHit")), "field 'target': no goal 'FrontHit'");
  EXPECT_EQ(why(command("flo", 0, "")).rfind("field 'op': unknown op 0", 0), 0u);
  EXPECT_EQ(node.bad_commands(), 7);
  // Robot names are matched without regard to case ("FLO" as in the channel name).
  EXPECT_EQ(why(command("FLO", C::OP_ACTIVATE, "Stop", 0.5)), "");
  EXPECT_EQ(net->active(), net->cm_id("Stop"));
  EXPECT_TRUE(net->manual_active());
  EXPECT_EQ(node.commands(), 8);
  EXPECT_EQ(node.bad_commands(), 7);
}

}  // namespace
}  // namespace abba::lcm::test

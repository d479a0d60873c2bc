// The node's options from a unit's parameters, and the node on a network that runs in
// real time (every access through RealtimeRunner's lock).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "harness.hpp"
#include "robots/abba/core/realtime_runner.hpp"

namespace abba::lcm::test {
namespace {

using C = cleaning::abba_command_t;

TEST(AbbaLcmOptions, FromParams) {
  auto p = pal::Params::parse("abba: {learnt_file: /tmp/x.yaml, save_period_s: 5, state_hz: 4}\n", "flo.yaml");
  const NodeOptions o = NodeOptions::from_params(p, "flo");
  EXPECT_EQ(o.robot, "flo");
  EXPECT_EQ(o.learnt_file, "/tmp/x.yaml");
  EXPECT_EQ(o.save_period_s, 5.0);
  EXPECT_EQ(o.state_hz, 4.0);
  EXPECT_NO_THROW(p.finish());  // every key was read

  pal::Params d;
  const NodeOptions def = NodeOptions::from_params(d, "joh");
  EXPECT_EQ(def.learnt_file, "");
  EXPECT_EQ(def.save_period_s, 30.0);
  EXPECT_EQ(def.state_hz, 10.0);

  auto bad = pal::Params::parse("abba:\n  save_period_s: -1\n", "flo.yaml");
  try {
    NodeOptions::from_params(bad, "flo");
    ADD_FAILURE() << "no error";
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find("flo.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("abba.save_period_s"), std::string::npos) << e.what();
  }
}

TEST(AbbaLcmOptions, RealtimeRunner) {
  const std::string file = scratch("flo.learnt.yaml");
  pal::UnitOptions uo;
  uo.name = "abba_rt";
  uo.log_level = "off";
  pal::Unit u(uo);
  auto net = load("flo_sweep_dump.yaml");
  RealtimeRunner runner(*net);
  NodeOptions o;
  o.robot = "flo";
  o.learnt_file = file;
  NetworkNode node(u, runner, registry(), o);
  runner.start();
  while (runner.spread_steps() < 50) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(node.build_state(0).active, "Follow");
  C c{};
  c.robot = "flo";
  c.op = C::OP_ACTIVATE;
  c.target = "Stop";
  c.duration_s = 30.0;
  EXPECT_EQ(node.apply(c), "");
  const auto m = node.build_state(1);
  EXPECT_EQ(m.active, "Stop");
  EXPECT_GE(m.step, 50);
  EXPECT_TRUE(runner.with_network([](Network& n) { return n.manual_active(); }));
  u.finish_run();  // saves while both threads run
  runner.stop();
  EXPECT_EQ(node.saves(), 1);
  EXPECT_EQ(node.save_errors(), 0);
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str().rfind("abba_learnt_state: 1\n", 0), 0u);
}

}  // namespace
}  // namespace abba::lcm::test

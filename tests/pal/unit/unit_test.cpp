// The unit framework end to end in one process: a unit runs its tasks on the wall
// clock and publishes HEALTH at its rate; in sim time it follows SIM_CLOCK in lockstep.
#include <gtest/gtest.h>

#include <thread>

#include "cleaning/health_t.hpp"
#include "pal/posix/signals.hpp"
#include "pal/simtime/lockstep.hpp"
#include "pal/unit/unit.hpp"
#include "tests/pal/simtime/tick_msg.hpp"

using pal::testing::tick_msg;

TEST(Unit, WallClockTasksAndHealth) {
  pal::UnitOptions o;
  o.name = "wall_unit";
  o.health_hz = 20;
  o.log_level = "warn";
  pal::Unit u(o);
  int runs = 0;
  u.every(100.0, "t", [&](int64_t) {
    if (++runs == 30) u.stop();
  });
  pal::LcmNode watcher;
  std::vector<cleaning::health_t> got;
  watcher.subscribe<cleaning::health_t>("HEALTH", [&](const cleaning::health_t& m, const std::string&, int64_t) {
    got.push_back(m);
  });
  const int64_t t0 = pal::monotonic_us();
  EXPECT_EQ(u.run(), 0);
  const double took = static_cast<double>(pal::monotonic_us() - t0) * 1e-6;
  EXPECT_EQ(runs, 30);
  EXPECT_GT(took, 0.28);      // 30 runs at 100 Hz: 0.29 s from the first
  EXPECT_LT(took, 1.0);
  // The last message (published at stop) may still be on its way.
  for (int i = 0; i < 200 && (got.empty() || got.back().state != "stopping"); ++i) watcher.handle(10);
  ASSERT_GE(got.size(), 3u);  // 20 Hz over 0.3 s, plus the final one
  EXPECT_EQ(got.back().state, "stopping");
  EXPECT_EQ(got.back().name, "wall_unit");
  EXPECT_GE(got.back().loops, 29);
}

TEST(Unit, SimClockLockstepFollowsTicks) {
  pal::UnitOptions o;
  o.name = "ls_unit";
  o.lockstep = true;
  o.log_level = "warn";
  pal::Unit u(o);
  std::vector<int64_t> at;
  u.every(50.0, "t", [&](int64_t now) { at.push_back(now); });
  std::thread th([&] { u.run(); });

  pal::LcmNode sim;
  pal::LockstepCoordinator coord(sim, {{"ls_unit"}, 0.2, 5.0, 5.0});
  ASSERT_TRUE(coord.wait_for_participants([] { return false; }));
  for (int64_t tick = 0; tick <= 10; ++tick) {
    ASSERT_TRUE(coord.tick(tick_msg(tick, tick == 10), [] { return false; }));
    // Lockstep: the tick's tasks have run before the coordinator goes on.
    EXPECT_EQ(u.clock().now_us(), tick * 10000);
  }
  th.join();
  // 50 Hz on 10 ms ticks: every other tick, from sim time 0 to 100 ms.
  EXPECT_EQ(at, (std::vector<int64_t>{0, 20000, 40000, 60000, 80000, 100000}));
}

TEST(Unit, AHeldLastTickIsFinishedBeforeTheUnitStops) {
  // A drive holds each tick until its master's SYNC; the last tick (stopping) too. Its
  // command must go out in every run, not only when the SYNC beat the stop.
  pal::UnitOptions o;
  o.name = "held_unit";
  o.lockstep = true;
  o.log_level = "warn";
  pal::Unit u(o);
  bool held = false;
  int polls_held = 0;
  std::vector<int64_t> finished;
  u.on_tick([&](int64_t, int64_t) {
    u.hold_tick();
    held = true;
    polls_held = 0;
  });
  u.on_poll([&] {
    if (!held || ++polls_held < 3) return;
    held = false;
    finished.push_back(u.clock().now_us());
    u.release_tick();
  });
  std::thread th([&] { u.run(); });

  pal::LcmNode sim;
  pal::LockstepCoordinator coord(sim, {{"held_unit"}, 0.2, 5.0, 5.0});
  ASSERT_TRUE(coord.wait_for_participants([] { return false; }));
  for (int64_t tick = 0; tick <= 3; ++tick) {
    ASSERT_TRUE(coord.tick(tick_msg(tick, tick == 3), [] { return false; }));
  }
  th.join();
  EXPECT_EQ(finished, (std::vector<int64_t>{0, 10000, 20000, 30000}));
}

TEST(Unit, AChangeOfStateIsToldSoonNotAtTheNextPeriod) {
  // Lockstep passes sim seconds in a wall second: a state held for less than the 1 Hz
  // period must still reach HEALTH (flo_faults.stuck_whisker once missed its "degraded").
  pal::UnitOptions o;
  o.name = "state_unit";
  o.lockstep = true;
  o.log_level = "warn";
  pal::Unit u(o);
  u.every(100.0, "t", [&](int64_t now) {
    if (now == 50000) u.health().set_state("degraded", "whisker left_rear stuck");
    if (now == 150000) u.health().set_state("running");
  });
  pal::LcmNode watcher;
  std::vector<cleaning::health_t> got;
  watcher.subscribe<cleaning::health_t>("HEALTH", [&](const cleaning::health_t& m, const std::string&, int64_t) {
    if (m.name == "state_unit") got.push_back(m);
  });
  std::thread th([&] { u.run(); });

  pal::LcmNode sim;
  pal::LockstepCoordinator coord(sim, {{"state_unit"}, 0.2, 5.0, 5.0});
  ASSERT_TRUE(coord.wait_for_participants([] { return false; }));
  const int64_t t0 = pal::monotonic_us();
  for (int64_t tick = 0; tick <= 20; ++tick) {
    ASSERT_TRUE(coord.tick(tick_msg(tick, tick == 20), [] { return false; }));
    // Time for the unit's loop to wake idle (at most 50 ms) after each change.
    if (tick == 5 || tick == 15) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    watcher.handle(0);
  }
  th.join();
  for (int i = 0; i < 200 && (got.empty() || got.back().state != "stopping"); ++i) watcher.handle(10);
  ASSERT_LT(pal::monotonic_us() - t0, 900000) << "the 1 Hz period could have told the changes";
  std::vector<std::pair<std::string, int64_t>> seen;
  for (const auto& m : got) seen.emplace_back(m.state + (m.detail.empty() ? "" : ": " + m.detail), m.utime);
  using S = std::vector<std::pair<std::string, int64_t>>;
  // The first HEALTH at start (running, before any tick: sim time 0), each change at the
  // sim time it was made, the last one at stop.
  EXPECT_EQ(seen, (S{{"running", 0}, {"degraded: whisker left_rear stuck", 50000}, {"running", 150000},
                     {"stopping", 200000}}));
}

namespace {
// A UnitMain with the common options, on the wall clock, quiet.
int run_unit_main(const char* name, const std::function<void(pal::Unit&)>& setup) {
  pal::UnitMain m(name, "a test unit");
  std::string prog = name, level = "--log-level=off";
  char* argv[] = {prog.data(), level.data(), nullptr};
  return m.run(2, argv, setup);
}
}  // namespace

// An exception in the middle of a run is a failure (status 1, which a launcher restarts),
// not a refusal of the configuration (status 2, which it does not): the stop hooks still
// run (a learnt state is saved) and the last HEALTH says what failed.
TEST(UnitMain, AnExceptionWhileRunningFailsAfterTheStopHooksNotRefuses) {
  pal::LcmNode watcher;
  std::vector<cleaning::health_t> got;
  watcher.subscribe<cleaning::health_t>("HEALTH", [&](const cleaning::health_t& m, const std::string&, int64_t) {
    if (m.name == "failing_unit") got.push_back(m);
  });
  bool saved = false;
  int runs = 0;
  const int status = run_unit_main("failing_unit", [&](pal::Unit& u) {
    u.on_stop([&] { saved = true; });
    u.every(100.0, "t", [&](int64_t) {
      if (++runs == 3) throw std::runtime_error("the third run broke");
    });
  });
  EXPECT_EQ(status, pal::kFailedStatus);
  EXPECT_EQ(status, 1);
  EXPECT_EQ(runs, 3);
  EXPECT_TRUE(saved);
  for (int i = 0; i < 200 && (got.empty() || got.back().state != "error"); ++i) watcher.handle(10);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back().state, "error");
  EXPECT_EQ(got.back().detail, "the third run broke");
}

// Before the run (setup, the parameters): a refusal, status 2, and nothing was begun.
TEST(UnitMain, AnExceptionBeforeTheRunIsARefusal) {
  bool saved = false;
  const int status = run_unit_main("refusing_unit", [&](pal::Unit& u) {
    u.on_stop([&] { saved = true; });
    throw pal::Error("refusing_unit.yaml:3: key 'x': expected a number");
  });
  EXPECT_EQ(status, pal::kRefusedStatus);
  EXPECT_EQ(status, 2);
  EXPECT_FALSE(saved);
}

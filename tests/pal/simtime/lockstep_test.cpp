// The lockstep protocol between a coordinator and participants in one process, with
// participants in threads of their own (each with its own LCM node, as processes would).
#include <gtest/gtest.h>

#include <atomic>
#include <fmt/format.h>
#include <thread>

#include "pal/simtime/lockstep.hpp"
#include "tests/pal/simtime/tick_msg.hpp"

namespace {
using pal::testing::tick_msg;

// A participant in its own thread that counts the ticks it has seen and can be told
// to go silent (as a hung process would).
struct Peer {
  std::string name;
  pal::LcmNode node;
  pal::SimClock clock;
  pal::LockstepParticipant part;
  std::atomic<int64_t> seen{0};
  std::atomic<bool> silent{false}, quit{false};
  std::thread th;
  explicit Peer(std::string n) : name(n), part(node, n, true, clock) {
    part.on_tick([this](const cleaning::sim_clock_t&) { ++seen; });
    th = std::thread([this] {
      while (!quit) {
        if (silent) { std::this_thread::sleep_for(std::chrono::milliseconds(5)); continue; }
        part.keep_registered(pal::monotonic_us());
        node.handle(5);
      }
    });
  }
  ~Peer() { quit = true; th.join(); }
};
}  // namespace

TEST(Lockstep, EveryParticipantSeesEveryTickInOrder) {
  pal::LcmNode sim;
  pal::LockstepCoordinator c(sim, {{"a", "b"}, 0.2, 5.0, 5.0});
  Peer a("a"), b("b");
  ASSERT_TRUE(c.wait_for_participants([] { return false; }));
  for (int64_t t = 0; t < 200; ++t) {
    ASSERT_TRUE(c.tick(tick_msg(t), [] { return false; }));
    // The coordinator returns only when both have done tick t.
    ASSERT_EQ(a.part.last_tick(), t);
    ASSERT_EQ(b.part.last_tick(), t);
  }
  EXPECT_EQ(a.seen, 200);
  EXPECT_EQ(b.seen, 200);
  EXPECT_EQ(a.part.gaps(), 0);
  EXPECT_EQ(a.clock.now_us(), 199 * 10000);
}

TEST(Lockstep, MissingParticipantsAreNamedAfterTheTimeout) {
  pal::LcmNode sim;
  pal::LockstepCoordinator c(sim, {{"here", "absent"}, 0.2, 5.0, 0.5});
  Peer here("here");
  try {
    c.wait_for_participants([] { return false; });
    FAIL() << "expected a timeout";
  } catch (const pal::Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("absent"), std::string::npos) << w;
    EXPECT_EQ(w.find("here,"), std::string::npos) << w;
  }
}

TEST(Lockstep, ARepeatedTickIsAcknowledgedAgainButRunOnce) {
  // As when an ack is lost: the coordinator re-publishes the tick.
  pal::LcmNode sim, watcher;
  int acks = 0;
  watcher.subscribe<cleaning::lockstep_ack_t>(pal::kAckChannel,
      [&](const cleaning::lockstep_ack_t& a, const std::string&, int64_t) { acks += a.tick == 0; });
  pal::LockstepCoordinator c(sim, {{"p"}, 0.2, 5.0, 5.0});
  Peer p("p");
  ASSERT_TRUE(c.wait_for_participants([] { return false; }));
  ASSERT_TRUE(c.tick(tick_msg(0), [] { return false; }));
  sim.publish(pal::kClockChannel, tick_msg(0));
  for (int i = 0; i < 100 && acks < 2; ++i) watcher.handle(10);
  EXPECT_EQ(acks, 2);
  EXPECT_EQ(p.seen, 1);
  EXPECT_GE(p.part.repeated_ticks(), 1);
}

TEST(Lockstep, ASilentParticipantIsDroppedAndTheRunGoesOn) {
  pal::LcmNode sim;
  pal::LockstepCoordinator c(sim, {{"ok", "hung"}, 0.05, 0.5, 5.0});
  Peer ok("ok"), hung("hung");
  ASSERT_TRUE(c.wait_for_participants([] { return false; }));
  ASSERT_TRUE(c.tick(tick_msg(0), [] { return false; }));
  hung.silent = true;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));   // out of its handle() call
  const int64_t t0 = pal::monotonic_us();
  ASSERT_TRUE(c.tick(tick_msg(1), [] { return false; }));
  const double waited = static_cast<double>(pal::monotonic_us() - t0) * 1e-6;
  EXPECT_GE(waited, 0.5);
  EXPECT_LT(waited, 2.0);
  ASSERT_EQ(c.dropped(), std::vector<std::string>{"hung"});
  EXPECT_GE(c.resends(), 1);
  // Every resend waited for the hung one, none for the one that answered.
  ASSERT_EQ(c.late().size(), 1u);
  EXPECT_EQ(c.late().at("hung"), c.resends());
  EXPECT_EQ(c.late_summary(), fmt::format("hung {}", c.resends()));
  ASSERT_TRUE(c.tick(tick_msg(2), [] { return false; }));
  EXPECT_EQ(ok.part.last_tick(), 2);
}

TEST(Lockstep, AParticipantThatLeavesIsNotWaitedFor) {
  pal::LcmNode sim;
  pal::LockstepCoordinator c(sim, {{"x"}, 0.2, 5.0, 5.0});
  auto x = std::make_unique<Peer>("x");
  ASSERT_TRUE(c.wait_for_participants([] { return false; }));
  ASSERT_TRUE(c.tick(tick_msg(0), [] { return false; }));
  x->quit = true;
  x->th.join();
  x->part.leave();
  x->th = std::thread([] {});
  for (int i = 0; i < 100 && !c.participants().empty(); ++i) sim.handle(10);
  EXPECT_TRUE(c.participants().empty());
  const int64_t t0 = pal::monotonic_us();
  ASSERT_TRUE(c.tick(tick_msg(1), [] { return false; }));
  EXPECT_LT(pal::monotonic_us() - t0, 100000);
}

TEST(Lockstep, ALateParticipantJoinsARunningLockstep) {
  pal::LcmNode sim;
  pal::LockstepCoordinator c(sim, {{}, 0.2, 5.0, 5.0});
  ASSERT_TRUE(c.tick(tick_msg(0), [] { return false; }));   // nobody to wait for
  Peer late("late");
  for (int i = 0; i < 100 && c.participants().empty(); ++i) sim.handle(10);
  ASSERT_EQ(c.participants().count("late"), 1u);
  ASSERT_TRUE(c.tick(tick_msg(1), [] { return false; }));
  EXPECT_EQ(late.part.last_tick(), 1);
}

TEST(Lockstep, AHeldTickIsAcknowledgedOnlyAtRelease) {
  pal::LcmNode sim, pnode;
  pal::SimClock clock;
  pal::LockstepParticipant part(pnode, "h", true, clock);
  std::atomic<bool> quit{false}, release_now{false};
  part.on_tick([&](const cleaning::sim_clock_t& m) {
    if (m.tick == 1) part.hold();
  });
  std::thread th([&] {
    while (!quit) {
      part.keep_registered(pal::monotonic_us());
      pnode.handle(5);
      if (release_now && part.held()) part.release();
    }
  });
  pal::LockstepCoordinator c(sim, {{"h"}, 0.05, 5.0, 5.0});
  ASSERT_TRUE(c.wait_for_participants([] { return false; }));
  ASSERT_TRUE(c.tick(tick_msg(0), [] { return false; }));
  std::thread releaser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    release_now = true;
  });
  const int64_t t0 = pal::monotonic_us();
  ASSERT_TRUE(c.tick(tick_msg(1), [] { return false; }));
  const double waited = static_cast<double>(pal::monotonic_us() - t0) * 1e-6;
  EXPECT_GE(waited, 0.29);   // resends of tick 1 while held were not acknowledged
  EXPECT_LT(waited, 1.0);
  EXPECT_GE(c.resends(), 2);
  ASSERT_TRUE(c.tick(tick_msg(2), [] { return false; }));
  quit = true;
  th.join();
  releaser.join();
}

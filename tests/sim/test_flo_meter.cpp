// Injected whisker faults and the Flo meter's truth, on a room worked by hand: 5 m square,
// inner wall faces 5 cm in from the edges (so the corners are at 0.05 and 4.95).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sim/world/flo_meter.hpp"
#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

const char* kFlo = "robots:\n  - {name: flo, kind: flo, pose: [2.5, 0.34, 0]}\n";

TEST(WhiskerFault, AStuckWhiskerReadsWhatItReadAtItsTime) {
  // Flo 0.34 m from the south wall (face at y=0.05), facing +x: the wall is on its right.
  // Turned to face -x, the wall is on its left: the left whiskers (mount y 0.18) touch it
  // at 0.34 - 0.05 - 0.18 = 0.11 m.
  World w(test::room(5, std::string("robots:\n  - {name: flo, kind: flo, pose: [2.5, 0.34, 180]}\n") +
                            "faults:\n  - {robot: flo, whisker: left_rear, mode: stuck, at_s: 0.5, until_s: 2.0}\n"));
  auto reading = [&](const std::vector<WhiskerReading>& ws, const std::string& n) {
    for (const auto& r : ws)
      if (r.name == n) return r.distance_m;
    return -1.0;
  };
  w.advance(0.6);
  EXPECT_NEAR(reading(w.whiskers(0), "left_rear"), 0.11, 0.005);
  EXPECT_TRUE(w.faultActive(0));
  // Driving away from the wall (turning right, away from it) does not move the stuck one.
  w.setWheelCommand(0, 3.0, -3.0);
  w.advance(0.5);
  EXPECT_NEAR(reading(w.whiskers(0), "left_rear"), 0.11, 0.005);
  EXPECT_GT(std::abs(reading(w.trueWhiskers(0), "left_rear") - 0.11), 0.02);
  w.setWheelCommand(0, 0, 0);
  w.advance(1.0);  // until_s: free again
  EXPECT_FALSE(w.faultActive(0));
  EXPECT_EQ(reading(w.whiskers(0), "left_rear"), reading(w.trueWhiskers(0), "left_rear"));
}

TEST(WhiskerFault, ErrorsNameTheKey) {
  EXPECT_THAT(errorOf([] { test::room(5, std::string(kFlo) + "faults:\n  - {robot: flo, whisker: nose, at_s: 1}\n"); }),
              HasSubstr("has no whisker 'nose'"));
  EXPECT_THAT(errorOf([] { test::room(5, std::string(kFlo) + "faults:\n  - {robot: bob, whisker: left_rear}\n"); }),
              HasSubstr("no robot named 'bob'"));
  EXPECT_THAT(errorOf([] { test::room(5, std::string(kFlo) + "faults:\n  - {robot: flo, whisker: left_rear, mode: bent}\n"); }),
              HasSubstr("unknown fault mode 'bent'"));
}

TEST(FloMeter, TheRoomsTruthIsFourInnerCornersAndFourWalls) {
  World w(test::room(5, kFlo));
  FloMeter m(w, 0);
  int inner = 0, outer = 0, walls = 0;
  for (const auto& l : m.truth()) {
    if (l.kind == "inner_corner") {
      ++inner;
      EXPECT_TRUE((std::abs(l.x - 0.06) < 0.02 || std::abs(l.x - 4.94) < 0.02) &&
                  (std::abs(l.y - 0.06) < 0.02 || std::abs(l.y - 4.94) < 0.02))
          << l.x << "," << l.y;
    }
    outer += l.kind == "outer_corner";
    walls += l.kind == "wall";
  }
  EXPECT_EQ(inner, 4);
  EXPECT_EQ(outer, 0);
  EXPECT_EQ(walls, 4);
  // Flo at (2.5, 0.34) facing +x: a corner reported 2.44 m ahead, 0.29 m to the right is
  // the south-east one; 1 m ahead is nothing.
  EXPECT_TRUE(m.report(w, "inner_corner", 2.44, -0.28));
  EXPECT_FALSE(m.report(w, "inner_corner", 1.0, -0.28));
  // A wall report on the south wall's face (0.29 m to the right) is real.
  EXPECT_TRUE(m.report(w, "wall", 0.0, -0.29));
  const auto s = m.summary();
  EXPECT_EQ(s.all.reported, 3);
  EXPECT_EQ(s.all.real, 2);
  EXPECT_EQ(s.all.passed, 0);  // no whisker has touched anything yet
}

// The corridor behind the lab's door has corners of its own, 0.11 m behind the lab's north
// wall: real for a Flo that went through the door, nothing for one in the lab.
TEST(FloMeter, CorridorFeaturesCountOnlyForAFloInTheCorridor) {
  World w(loadScenario(test::scenarioPath("lab.yaml")));
  FloMeter m(w, 0);
  auto find = [&](const char* kind, double x, double y) -> const FloMeter::True* {
    for (const auto& l : m.truth())
      if (l.kind == kind && std::hypot(l.x - x, l.y - y) < 0.03) return &l;
    return nullptr;
  };
  const auto* corridor = find("inner_corner", 6.56, 8.06);
  const auto* lab = find("inner_corner", 0.06, 7.94);
  ASSERT_NE(corridor, nullptr);
  ASSERT_NE(lab, nullptr);
  EXPECT_TRUE(corridor->behind_door);
  EXPECT_FALSE(lab->behind_door);
  // Flo at its start (0.6, 1.5) facing north (+y): forward is +y, left is -x.
  EXPECT_FALSE(m.report(w, "inner_corner", 8.06 - 1.5, 0.6 - 6.56));  // the corridor's, from the lab
  EXPECT_TRUE(m.report(w, "inner_corner", 7.94 - 1.5, 0.6 - 0.06));   // the lab's own
}

TEST(FloMeter, WallDistanceAgainstTruthAlongAStraightWall) {
  // Facing -x at 0.34 m from the south wall: it is on the left, 0.29 m from the centre...
  // (0.34 - 0.05). Driving straight at 0.2 m/s for 4 s: 2 s to settle, then samples.
  World w(test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [4.0, 0.34, 180]}\n"));
  FloMeterConfig c;
  c.set_distance = 0.30;
  FloMeter m(w, 0, c);
  w.setWheelCommand(0, 4.0, 4.0);
  for (int i = 0; i < 400; ++i) {
    w.advance(0.01);
    m.sample(w);
  }
  const auto s = m.summary();
  EXPECT_GT(s.wall_samples, 100);
  EXPECT_NEAR(s.wall_rms, 0.01, 0.002);  // 0.29 against 0.30
}

}  // namespace
}  // namespace cleaning::sim

// Contacts with the kinematic actors. A person or a door has unlimited force: walking or
// swinging on into a robot caught against a wall used to squeeze it until ODE flung it
// (Flo, seed 2, t 141.6 s: the closing corridor door threw it 1 m at 3.5 m/s and left it
// upside down, wheels spinning, for the rest of the run). People and doors now give way
// to a robot in their way (a person steps around it after a while); a robot thrown or
// tipped over is named as an upset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/world/give_way.hpp"
#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

// Steps `seconds`, keeping the fastest the robot went over the floor.
double advanceWatching(World& w, double seconds, double fastest = 0) {
  for (long i = std::lround(seconds / w.stepSize()); i > 0; --i) {
    w.step();
    fastest = std::max(fastest, std::abs(w.truth().robots[0].speed_m_s));
  }
  return fastest;
}

// A wall across y = 6 with a doorway from x = 3.0 to 3.9; the door, hinged at (3, 6),
// stands open into the room (leaf from (3, 6) down to (3, 5.1)) and shuts at t = 4 s.
World doorRoom() {
  return World(test::room(8,
      "  - {from: [0, 6], to: [3.0, 6]}\n  - {from: [3.9, 6], to: [8, 6]}\n"
      "doors:\n  - {name: d, hinge: [3.0, 6.0], closed_heading_deg: 0, width: 0.9, swing_deg: -90,"
      " swing_time_s: 2.5, initially_open: true, schedule: [{t: 4, open: false}]}\n"
      "robots:\n  - {name: flo, kind: flo, pose: [4.6, 5.72, 180]}\n"));
}

TEST(Contacts, AClosingDoorStopsForARobotInItsSwingAndShutsOnceItLeaves) {
  World w = doorRoom();
  w.setWheelCommand(0, 6.0, 6.0);  // west along the wall into the door's swing
  double fastest = advanceWatching(w, 3.0);
  w.setWheelCommand(0, 0.0, 0.0);
  fastest = advanceWatching(w, 7.0, fastest);  // the door would have shut at 6.5 s
  const auto t = w.truth();
  EXPECT_LT(fastest, 0.5);
  EXPECT_TRUE(w.upsets().empty()) << w.upsets().front().what << " at " << w.upsets().front().t;
  EXPECT_NEAR(t.robots[0].pose.y, 5.72, 0.03);  // where it stopped, against nothing
  EXPECT_GT(t.doors[0].open, 0.1);              // held open by the robot in its way
  EXPECT_GT(t.doors[0].gave_way_s, 2.0);
  w.setWheelCommand(0, -6.0, -6.0);  // backs out east, away from the leaf
  fastest = advanceWatching(w, 4.0, fastest);
  EXPECT_LT(fastest, 0.5);
  EXPECT_DOUBLE_EQ(w.truth().doors[0].open, 0.0);  // caught up with its schedule: shut
  EXPECT_TRUE(w.upsets().empty());
}

// A person walks south at 0.8 m/s to (3, 0.3), into a robot standing against the south
// wall (inner face y = 0.05): it would press the robot into the wall.
World personAndRobotAtTheWall() {
  return World(test::room(6,
      "people:\n  - {name: p, path: [[3, 3], [3, 0.3]], speed: 0.8, loop: false}\n"
      "robots:\n  - {name: joh, kind: joh, pose: [3.0, 0.33, 0]}\n"));
}

TEST(Contacts, APersonStopsForARobotPinnedAgainstAWallInsteadOfCrushingIt) {
  World w = personAndRobotAtTheWall();
  double fastest = advanceWatching(w, 5.5);  // there at 2.8 s, waits for 3 s
  const auto t = w.truth();
  EXPECT_LT(fastest, 0.5);
  EXPECT_TRUE(w.upsets().empty()) << w.upsets().front().what << " at " << w.upsets().front().t;
  EXPECT_NEAR(t.robots[0].pose.x, 3.0, 0.01);  // not pushed
  EXPECT_NEAR(t.robots[0].pose.y, 0.33, 0.01);
  // The person waits a margin clear of the robot's outline (the tyres 0.185 m from its axis).
  EXPECT_NEAR(t.people[0].pose.y, 0.33 + 0.185 + 0.22 + kGiveWayMargin, 0.005);
  EXPECT_GT(t.people[0].gave_way_s, 2.0);
  // Out of patience it steps around the robot, which it passes without touching.
  double lowest = 3;
  for (int i = 0; i < 150; ++i) {
    fastest = advanceWatching(w, 0.01, fastest);
    lowest = std::min(lowest, w.truth().people[0].pose.y);
  }
  EXPECT_NEAR(lowest, 0.3, 0.01);
  EXPECT_NEAR(w.truth().people[0].gave_way_s, kPatience, 0.01);
  EXPECT_LT(fastest, 0.5);
  EXPECT_NEAR(w.truth().robots[0].pose.y, 0.33, 0.01);
  EXPECT_EQ(w.metrics().robots[0].collisions, 0);
  w.advance(3.0);  // back up its path, clear of the robot: solid again
  EXPECT_NEAR(w.truth().robots[0].pose.y, 0.33, 0.01);
  EXPECT_TRUE(w.upsets().empty());
}

TEST(Contacts, APersonWalksOnOnceTheRobotHasLeft) {
  World w = personAndRobotAtTheWall();
  w.advance(4.0);
  EXPECT_GT(w.truth().people[0].pose.y, 0.75);  // waiting
  w.setWheelCommand(0, 6.0, 6.0);  // east along the wall, out of the way
  double lowest = 3;
  for (int i = 0; i < 400; ++i) {
    w.advance(0.01);
    lowest = std::min(lowest, w.truth().people[0].pose.y);
  }
  EXPECT_NEAR(lowest, 0.3, 0.01);  // reached the end of its path
  EXPECT_TRUE(w.upsets().empty());
}

TEST(Contacts, GivingWayRepeatsToTheBit) {  // waiting and stepping around are state, not chance
  World a = personAndRobotAtTheWall(), b = personAndRobotAtTheWall();
  a.advance(8.0);
  b.advance(8.0);
  EXPECT_EQ(a.stateHash(), b.stateHash());
  EXPECT_DOUBLE_EQ(a.truth().people[0].gave_way_s, b.truth().people[0].gave_way_s);
}

TEST(Contacts, ARobotFasterThanAnythingCanDriveItIsNamedAsThrown) {
  World w(test::room(8, "robots:\n  - {name: flo, kind: flo, pose: [1, 4, 0]}\n"));
  w.setWheelCommand(0, 60.0, 60.0);  // 3 m/s: no drive of the lab's goes near that
  w.advance(0.8);
  ASSERT_EQ(w.upsets().size(), 1u);  // one event for one throw, not one a step
  EXPECT_EQ(w.upsets()[0].what, "thrown");
  EXPECT_EQ(w.upsets()[0].robot, "flo");
  EXPECT_GT(w.upsets()[0].speed_m_s, 1.0);
  EXPECT_EQ(w.metrics().robots[0].upsets, 1);
  EXPECT_GT(w.metrics().robots[0].max_speed_m_s, 1.5);
}

// A collision is named by what was touched and where the scenario puts it, once per
// contact however long it lasts, so that a run's collisions can each be looked into.
TEST(Contacts, ACollisionIsNamedOnceWithWhatWasTouched) {
  World w(test::room(6, "poles:\n  - {center: [3.5, 3.0], radius: 0.05}\n"
                        "robots:\n  - {name: flo, kind: flo, pose: [2.5, 3.0, 0]}\n"));
  w.advance(1.0);
  EXPECT_TRUE(w.collisions().empty());  // standing on the floor is no collision
  w.setWheelCommand(0, 4.0, 4.0);  // 0.2 m/s east, into the pole
  w.advance(6.0);                  // and on pushing against it
  ASSERT_EQ(w.collisions().size(), 1u);
  const CollisionEvent& e = w.collisions()[0];
  EXPECT_EQ(e.robot, "flo");
  EXPECT_EQ(e.part, "chassis");
  EXPECT_EQ(e.other.rfind("pole at room.yaml:10", 0), 0u) << e.other;
  EXPECT_NEAR(e.x, 3.45, 0.02);  // the pole's west face
  EXPECT_NEAR(e.y, 3.0, 0.05);
  EXPECT_GT(e.t, 1.0);
  EXPECT_LT(e.pose.x, 3.45);
  EXPECT_EQ(w.metrics().robots[0].collisions, 1);
}

TEST(Contacts, FootprintDistances) {
  const Footprint f{{1, 1, M_PI / 2}, 0.2, 0.1};  // 0.2 along +y, 0.1 along x
  EXPECT_NEAR(distanceTo(f, {1, 1.5}), 0.3, 1e-12);
  EXPECT_NEAR(distanceTo(f, {1.4, 1}), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(distanceTo(f, {1.05, 1.1}), 0.0);
  EXPECT_NEAR(distanceTo(f, {0, 1.5}, {2, 1.5}), 0.3, 1e-12);  // a segment passing above
  EXPECT_DOUBLE_EQ(distanceTo(f, {0, 1}, {2, 1}), 0.0);        // one crossing it
  EXPECT_NEAR(distanceTo(f, {1.3, 1.4}, {1.3, 2}), std::hypot(0.2, 0.2), 1e-12);
  EXPECT_TRUE(refused(0.05, 0.01, 0.0));
  EXPECT_FALSE(refused(0.01, 0.05, 0.0));  // moving away is always allowed
  EXPECT_FALSE(refused(0.5, 0.4, 0.0));    // still clear
}

}  // namespace
}  // namespace cleaning::sim

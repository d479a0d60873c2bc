// People, doors and the lighting follow their schedules.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/actors.hpp"
#include "sim/world/give_way.hpp"
#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

TEST(Actors, PersonWalksTheLoopAtSpeedAndPauses) {
  PersonSpec p;
  p.path = {{0, 0}, {4, 0}, {4, 2}};
  p.speed = 1.0;
  p.pause_s = 1.0;
  EXPECT_NEAR(personAt(p, 2.0).pose.x, 2.0, 1e-9);
  EXPECT_NEAR(personAt(p, 2.0).vx, 1.0, 1e-9);
  EXPECT_NEAR(personAt(p, 4.5).pose.x, 4.0, 1e-9);  // pausing at the corner
  EXPECT_NEAR(personAt(p, 4.5).vx, 0.0, 1e-9);
  EXPECT_NEAR(personAt(p, 6.0).pose.y, 1.0, 1e-9);
  // Loop back to the start: 4 + 1 + 2 + 1 + sqrt(20) + 1 seconds.
  const double cycle = 9.0 + std::sqrt(20.0);
  EXPECT_NEAR(personAt(p, cycle + 2.0).pose.x, 2.0, 1e-9);
  p.loop = false;  // back and forth: after the last point it walks back
  EXPECT_NEAR(personAt(p, 4 + 1 + 2 + 1 + 1).pose.y, 1.0, 1e-9);
  p.start_delay_s = 5;
  EXPECT_NEAR(personAt(p, 4).pose.x, 0.0, 1e-9);
}

TEST(Actors, DoorFollowsItsScheduleAndRepeats) {
  DoorSpec d;
  d.swing_time_s = 2;
  d.schedule = {{10, true}, {20, false}};
  d.period_s = 30;
  EXPECT_DOUBLE_EQ(doorOpenAt(d, 5), 0.0);
  EXPECT_NEAR(doorOpenAt(d, 11), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(doorOpenAt(d, 15), 1.0);
  EXPECT_NEAR(doorOpenAt(d, 21.5), 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(doorOpenAt(d, 25), 0.0);
  EXPECT_NEAR(doorOpenAt(d, 41), 0.5, 1e-9);
}

TEST(Actors, LightingIsPiecewiseLinearAndPeriodic) {
  LightingSpec l;
  l.keys = {{0, 1.0}, {10, 0.5}, {20, 0.5}};
  l.period_s = 30;
  EXPECT_DOUBLE_EQ(brightnessAt(l, 5), 0.75);
  EXPECT_DOUBLE_EQ(brightnessAt(l, 15), 0.5);
  EXPECT_DOUBLE_EQ(brightnessAt(l, 35), 0.75);
}

TEST(Actors, APersonWaitsForARobotInItsWay) {
  // People give way (give_way.hpp): this one stops short of the robot rather than push it.
  World w(test::room(6, "people:\n  - {name: p, path: [[1, 3], [5, 3]], speed: 0.5, loop: false}\n"
                        "robots:\n  - {name: flo, kind: flo, pose: [3, 3.2, 90]}\n"));
  w.advance(6.0);
  const auto t = w.truth();
  ASSERT_EQ(t.people.size(), 1u);
  // Its radius, the robot's half width over the tyres (0.17 + 0.03 / 2) and the margin short
  // of its axis.
  const double stop_x = 3.0 - 0.22 - 0.185 - kGiveWayMargin;
  EXPECT_NEAR(t.people[0].pose.x, stop_x, 0.002);
  EXPECT_NEAR(t.people[0].gave_way_s, 6.0 - (stop_x - 1.0) / 0.5, 0.01);
  EXPECT_LT(std::hypot(t.robots[0].pose.x - 3, t.robots[0].pose.y - 3.2), 0.005);
  EXPECT_EQ(w.metrics().robots[0].collisions, 0);
}

TEST(Actors, AnOpenDoorLetsARobotThrough) {
  const std::string yaml =
      "doors:\n  - {name: d, hinge: [5.5, 2.55], closed_heading_deg: 90, width: 0.9, swing_deg: -90,"
      " schedule: [{t: 0.5, open: true}]}\n"
      "robots:\n  - {name: flo, kind: flo, pose: [4.5, 3.0, 0]}\n";
  // A wall at x = 5.5 from y = 0 to 2.55 and from 3.45 to 6, the door between.
  World w(test::room(8, "  - {from: [5.5, 0], to: [5.5, 2.55]}\n  - {from: [5.5, 3.45], to: [5.5, 8]}\n" + yaml));
  EXPECT_DOUBLE_EQ(w.truth().doors[0].open, 0.0);
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(6.0);
  EXPECT_DOUBLE_EQ(w.truth().doors[0].open, 1.0);
  EXPECT_GT(w.truth().robots[0].pose.x, 6.0);  // through the doorway
}

}  // namespace
}  // namespace cleaning::sim

// Flo's brush carries litter and dumps it as a pile; Joh's vacuum removes litter under
// its nozzle but cannot reach litter near walls and furniture.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

std::string pointsYaml(double x0, double x1, double y, int n) {
  std::string s = "litter:\n  points: [";
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * i / (n - 1);
    s += (i ? ", [" : "[") + std::to_string(x) + ", " + std::to_string(y) + "]";
  }
  return s + "]\n";
}

int count(const World& w, LitterState s) {
  int n = 0;
  for (const auto& p : w.litter()) n += p.state == s;
  return n;
}

TEST(Brush, CarriesLitterAndDumpsItAsAPile) {
  // Ten particles on Flo's track, 0.5 to 1.5 m ahead; the brush trails the body.
  World w(test::room(6, pointsYaml(2.0, 3.0, 3.05, 10) + "robots:\n  - {name: flo, kind: flo, pose: [1.5, 3, 0]}\n"));
  w.setTool(0, true);
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(6.5);  // 1.9 m: the brush (0.25 m behind the centre) has passed x = 3.0
  w.setWheelCommand(0, 0, 0);
  w.advance(0.5);
  EXPECT_EQ(count(w, LitterState::InBrush), 10);
  EXPECT_EQ(w.toolLoad(0), 10);
  const Pose2 p = w.truth().robots[0].pose;
  for (const auto& q : w.litter()) {  // carried with the robot, inside the brush footprint
    const double lx = std::cos(p.theta) * (q.x - p.x) + std::sin(p.theta) * (q.y - p.y);
    EXPECT_NEAR(lx, -0.25, 0.05 + 1e-9);
  }
  EXPECT_EQ(w.metrics().litter.in_brush, 10);
  w.setTool(0, false);  // lifting the brush leaves the load as a pile
  EXPECT_EQ(count(w, LitterState::InPile), 10);
  ASSERT_EQ(w.piles().size(), 1u);
  const Pile& pile = w.piles()[0];
  EXPECT_EQ(pile.size, 10);
  EXPECT_NEAR(pile.x, p.x + std::cos(p.theta) * -0.25 - std::sin(p.theta) * 0.05, 1e-6);
  double cx = 0, cy = 0;
  for (const auto& q : w.litter()) {
    EXPECT_LT(std::hypot(q.x - pile.x, q.y - pile.y), 0.06) << "a pile, not a line";
    cx += q.x / 10, cy += q.y / 10;
  }
  EXPECT_NEAR(cx, pile.x, 0.02);
  EXPECT_NEAR(cy, pile.y, 0.02);
  EXPECT_EQ(w.metrics().litter.in_piles, 10);
  EXPECT_EQ(w.metrics().litter.piles, 1);
  EXPECT_EQ(w.toolLoad(0), 0);
  // Driving on with the brush up leaves the pile where it is.
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(1.0);
  EXPECT_EQ(count(w, LitterState::InPile), 10);
}

TEST(Brush, HoldsNoMoreThanItsCapacity) {
  World w(test::room(6, pointsYaml(2.0, 3.0, 3.0, 10) +
                            "robots:\n  - {name: flo, kind: flo, pose: [1.5, 3, 0], brush: {capacity: 4}}\n"));
  w.setTool(0, true);
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(6.5);
  EXPECT_EQ(count(w, LitterState::InBrush), 4);
  EXPECT_EQ(count(w, LitterState::Floor), 6);
  EXPECT_EQ(w.dumpTool(0), 4);  // dump while the brush stays down
  EXPECT_TRUE(w.toolOn(0));
  EXPECT_EQ(count(w, LitterState::InPile), 4);
  // Driving on with the brush down leaves the fresh pile behind...
  w.advance(2.0);
  EXPECT_EQ(count(w, LitterState::InPile), 4);
  EXPECT_EQ(count(w, LitterState::InBrush), 0);
  // ...but sweeping back over it picks it up again.
  w.setWheelCommand(0, -6.0, -6.0);
  w.advance(2.5);
  EXPECT_EQ(count(w, LitterState::InPile), 0);
  EXPECT_EQ(count(w, LitterState::InBrush), 4);
}

TEST(Brush, ReachesLitterAgainstTheWallOnItsLeft) {
  // Wall following 0.1 m from the north wall (inner face 5.95): the brush reaches past
  // the robot's left side to the wall, where Joh cannot vacuum.
  World w(test::room(6, pointsYaml(2.0, 4.0, 5.90, 8) + "robots:\n  - {name: flo, kind: flo, pose: [1.2, 5.67, 0]}\n"));
  w.setTool(0, true);
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(11.0);
  EXPECT_EQ(count(w, LitterState::InBrush), 8);
  EXPECT_EQ(w.metrics().litter.wall_zone_on_floor, 0);
}

TEST(Vacuum, RemovesLitterUnderTheNozzleButNoneNearAWall) {
  // Joh drives east along the north wall, its centre 0.22 m from it; one line of litter
  // on its track in the open (y = 3) would be reached by a second run; here a line 0.15 m
  // from the wall lies under the nozzle's path but is too close to the wall.
  std::string pts = "litter:\n  points: [";
  for (int i = 0; i < 8; ++i) pts += (i ? ", " : "") + std::string("[") + std::to_string(2.0 + 0.25 * i) + ", 5.80]";
  pts += "]\n";
  World w(test::room(6, pts + "robots:\n  - {name: joh, kind: joh, pose: [1.5, 5.73, 0]}\n"));
  w.setTool(0, true);
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(11.0);
  EXPECT_GT(w.truth().robots[0].pose.x, 4.0);
  EXPECT_EQ(count(w, LitterState::Vacuumed), 0);
  EXPECT_EQ(w.metrics().litter.on_floor, 8);

  World open(test::room(6, pointsYaml(2.0, 3.75, 3.05, 8) + "robots:\n  - {name: joh, kind: joh, pose: [1.5, 3, 0]}\n"));
  open.setWheelCommand(0, 6.0, 6.0);
  open.advance(3.0);  // vacuum off for the first 0.9 m: passes over the first particles
  const int passed = count(open, LitterState::Floor);
  open.setTool(0, true);
  open.advance(8.0);
  EXPECT_EQ(passed, 8);
  const int removed = count(open, LitterState::Vacuumed);
  EXPECT_GE(removed, 5);
  EXPECT_EQ(open.toolLoad(0), removed);
  EXPECT_EQ(open.metrics().litter.vacuumed, removed);
  for (const auto& q : open.litter()) {
    if (q.state == LitterState::Floor) {
      EXPECT_LT(q.x, 2.0 + 0.9 + 0.2);  // only those it passed with the vacuum off
    }
  }
}

TEST(Vacuum, EatsAPileFloDumped) {
  World w(test::room(6, pointsYaml(2.0, 2.6, 3.05, 12) + "robots:\n  - {name: flo, kind: flo, pose: [1.5, 3, 0]}\n"
                                                        "  - {name: joh, kind: joh, pose: [1.5, 1.5, 0]}\n"));
  const int flo = w.robotIndex("flo"), joh = w.robotIndex("joh");
  w.setTool(flo, true);
  w.setWheelCommand(flo, 6.0, 6.0);
  w.advance(5.0);
  w.setWheelCommand(flo, 0, 0);
  w.setTool(flo, false);  // pile under the brush, 0.25 m behind Flo
  ASSERT_EQ(w.piles().size(), 1u);
  const Pile pile = w.piles()[0];
  // Flo drives on; Joh servos onto the pile with its vacuum on.
  w.setWheelCommand(flo, 6.0, 6.0);
  w.advance(2.0);
  w.setWheelCommand(flo, 0, 0);
  w.setTool(joh, true);
  for (int i = 0; i < 3000 && count(w, LitterState::Vacuumed) < 12; ++i) {
    const Pose2 p = w.truth().robots[static_cast<size_t>(joh)].pose;
    const double bearing = std::remainder(std::atan2(pile.y - p.y, pile.x - p.x) - p.theta, 2 * M_PI);
    const double v = std::hypot(pile.x - p.x, pile.y - p.y) > 0.02 ? 4.0 * std::max(0.0, std::cos(bearing)) : 0.0;
    w.setWheelCommand(joh, v - 3.0 * bearing, v + 3.0 * bearing);
    w.advance(0.01);
  }
  EXPECT_EQ(count(w, LitterState::Vacuumed), 12);
  EXPECT_EQ(w.metrics().litter.in_piles, 0);
}

}  // namespace
}  // namespace cleaning::sim

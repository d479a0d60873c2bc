// Whiskers, sonar and the bump sensor against geometry worked by hand. The room is 6 m
// square with walls centred on its edges, 10 cm thick: inner faces at 0.05 and 5.95.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

constexpr double kInner = 5.95;

const WhiskerReading& named(const std::vector<WhiskerReading>& all, const std::string& name) {
  for (const auto& w : all)
    if (w.name == name) return w;
  throw std::runtime_error("no whisker " + name);
}

TEST(Whiskers, LeftWhiskersMeasureTheWallBesideTheRobot) {
  // Facing east along the north wall, the left side 0.12 m from it: mounts at y+0.18.
  World w(test::room(6, "robots:\n  - {name: flo, kind: flo, pose: [3, 5.65, 0]}\n"));
  w.advance(0.2);  // settle on the wheels
  const auto r = w.whiskers(0);
  ASSERT_EQ(r.size(), 4u);
  const double y = w.truth().robots[0].pose.y;
  const double d = kInner - (y + 0.18);
  for (const char* name : {"left_front", "left_rear"}) {
    const auto& wh = named(r, name);
    EXPECT_TRUE(wh.touching);
    EXPECT_NEAR(wh.distance_m, d, 0.002) << name;
    EXPECT_NEAR(wh.deflection, (0.25 - d) / 0.25, 0.01) << name;
  }
  for (const char* name : {"front_left", "front_right"}) {
    EXPECT_FALSE(named(r, name).touching);
    EXPECT_DOUBLE_EQ(named(r, name).deflection, 0.0);
    EXPECT_DOUBLE_EQ(named(r, name).distance_m, 0.15);
  }
}

TEST(Whiskers, AngledToTheWallTheFrontWhiskerReadsShorter) {
  const double heading = 8.0 * M_PI / 180;  // nose turned towards the wall
  World w(test::room(6, "robots:\n  - {name: flo, kind: flo, pose: [3, 5.62, 8]}\n"));
  w.advance(0.2);
  const Pose2 p = w.truth().robots[0].pose;
  ASSERT_NEAR(p.theta, heading, 0.002);
  const auto r = w.whiskers(0);
  for (auto [name, mx] : {std::pair{"left_front", 0.12}, {"left_rear", -0.12}}) {
    const double my = 0.18;
    const double wy = p.y + std::sin(p.theta) * mx + std::cos(p.theta) * my;
    // The whisker points at heading + 90 deg: it meets the wall after (5.95 - wy) / cos(heading).
    const double d = (kInner - wy) / std::cos(p.theta);
    EXPECT_NEAR(named(r, name).distance_m, d, 0.002) << name;
  }
  EXPECT_LT(named(r, "left_front").distance_m, named(r, "left_rear").distance_m - 0.02);
}

TEST(Whiskers, FrontWhiskersTouchAPoleAhead) {
  // A pole of radius 5 cm centred 0.35 m ahead of the front-left whisker root.
  World w(test::room(6, "poles:\n  - {center: [3.55, 3.1], radius: 0.05}\n"
                        "robots:\n  - {name: flo, kind: flo, pose: [3, 3, 0]}\n"));
  w.advance(0.1);
  const auto r = w.whiskers(0);
  // root at (3.20, 3.10): the pole's surface is at x = 3.50.
  EXPECT_FALSE(named(r, "front_left").touching);  // 0.30 m away: beyond its 0.15 m length
  EXPECT_DOUBLE_EQ(named(r, "front_left").distance_m, 0.15);
  World near(test::room(6, "poles:\n  - {center: [3.35, 3.1], radius: 0.05}\n"
                           "robots:\n  - {name: flo, kind: flo, pose: [3, 3, 0]}\n"));
  near.advance(0.1);
  const auto r2 = near.whiskers(0);
  EXPECT_TRUE(named(r2, "front_left").touching);
  EXPECT_NEAR(named(r2, "front_left").distance_m, 0.10, 0.003);
  EXPECT_NEAR(named(r2, "front_left").deflection, (0.15 - 0.10) / 0.15, 0.02);
  EXPECT_FALSE(named(r2, "front_right").touching);  // root at y = 2.9 passes below the pole
}

TEST(Sonar, RangesToWallsAndAPole) {
  World w(test::room(6, "poles:\n  - {center: [2, 1.5], radius: 0.1}\n"
                        "robots:\n  - {name: joh, kind: joh, pose: [2, 3, 0], sonar: {noise_sd: 0}}\n"));
  w.advance(0.1);
  const auto s = w.sonar(0);
  ASSERT_EQ(s.size(), 8u);
  // Sensors on a 0.2 m ring, at bearings 0, 45, ... 315 degrees.
  EXPECT_FALSE(s[0].echo);                        // east: 5.95 - 2.2 = 3.75 > 3 m range
  EXPECT_DOUBLE_EQ(s[0].range_m, 3.0);
  EXPECT_NEAR(s[2].range_m, kInner - 3.2, 0.003);  // north
  EXPECT_NEAR(s[4].range_m, 1.8 - 0.05, 0.003);    // west
  EXPECT_NEAR(s[6].range_m, 2.8 - 1.6, 0.003);     // south: the pole's surface at y = 1.6
  // North-west at 135 degrees from (1.859, 3.141): the beam's edge ray, 10 degrees nearer
  // the west wall's normal, meets it first.
  EXPECT_NEAR(s[3].range_m, (1.8586 - 0.05) / std::cos(M_PI / 4 - 0.35 / 2), 0.004);
  EXPECT_NEAR(s[2].angle_rad, M_PI / 2, 1e-12);
}

// A chair leg (3 cm) 0.3 m out, 6.5 deg off the beam's axis: between the rays of a fan of
// three (0 and 10 deg), on the default fan's (5 and 7.5 deg). Outside the cone: silence.
TEST(Sonar, AThinLegAnywhereInTheConeIsHeard) {
  auto joh_with_leg_at = [](double off_deg, const std::string& sonar) {
    const double a = off_deg * M_PI / 180;
    const std::string pole = "poles:\n  - {center: [" + std::to_string(2.2 + 0.3 * std::cos(a)) + ", " +
                             std::to_string(3 + 0.3 * std::sin(a)) + "], radius: 0.015}\n";
    World w(test::room(6, pole + "robots:\n  - {name: joh, kind: joh, pose: [2, 3, 0], sonar: {noise_sd: 0" +
                              sonar + "}}\n"));
    w.advance(0.1);
    return w.sonar(0)[0];  // east, from (2.2, 3)
  };
  const auto heard = joh_with_leg_at(6.5, "");
  ASSERT_TRUE(heard.echo);
  EXPECT_NEAR(heard.range_m, 0.3 - 0.015, 0.004);
  EXPECT_FALSE(joh_with_leg_at(6.5, ", rays_per_beam: 3").echo) << "the leg is not between the sparse fan's rays";
  EXPECT_FALSE(joh_with_leg_at(14.0, "").echo);  // the east wall is 3.75 m away, beyond the range
}

TEST(Sonar, NoiseIsSeededAndSmall) {
  const std::string y = "robots:\n  - {name: joh, kind: joh, pose: [2, 3, 0], sonar: {noise_sd: 0.02}}\n";
  World a(test::room(6, y)), b(test::room(6, y));
  double sum = 0, sum2 = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const auto ra = a.sonar(0), rb = b.sonar(0);
    EXPECT_EQ(ra[2].range_m, rb[2].range_m);
    const double e = ra[2].range_m - (kInner - 3.2);
    sum += e, sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.006);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.005);
}

TEST(Bump, PressedOnlyAgainstAnObstacleAndNotACollision) {
  World w(test::room(6, "robots:\n  - {name: joh, kind: joh, pose: [5, 3, 0]}\n"));
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(0.5);
  EXPECT_FALSE(w.bump(0).pressed);  // 0.75 m from the wall
  w.advance(4.0);
  const auto b = w.bump(0);
  EXPECT_TRUE(b.pressed);
  EXPECT_NEAR(b.angle_rad, 0.0, 0.1);  // straight ahead
  // The bumper stands 3 cm proud of the body: the body itself never touched the wall.
  EXPECT_NEAR(w.truth().robots[0].pose.x, kInner - 0.23, 0.02);
  EXPECT_EQ(w.metrics().robots[0].collisions, 0);
  w.setWheelCommand(0, -4.0, -4.0);
  w.advance(0.5);
  EXPECT_FALSE(w.bump(0).pressed);
}

TEST(Whiskers, FeelABookButNotACable) {
  World w(test::room(6, "books:\n  - {center: [3.3, 3.1], size: [0.1, 0.2]}\n"
                        "cables:\n  - [[3.3, 2.7], [3.3, 2.95]]\n"
                        "robots:\n  - {name: flo, kind: flo, pose: [3, 3, 0]}\n"));
  w.advance(0.1);
  const auto r = w.whiskers(0);
  EXPECT_TRUE(named(r, "front_left").touching);  // root (3.2, 3.1): the book's face at 3.25
  EXPECT_NEAR(named(r, "front_left").distance_m, 0.05, 0.003);
  EXPECT_FALSE(named(r, "front_right").touching);  // root (3.2, 2.9): only the cable ahead
}

TEST(Bump, ABookOnTheFloorPressesIt) {
  World w(test::room(6, "books:\n  - {center: [4, 3], size: [0.25, 0.4]}\n"
                        "robots:\n  - {name: joh, kind: joh, pose: [3, 3, 0]}\n"));
  w.setWheelCommand(0, 5.0, 5.0);
  bool pressed = false;
  for (int i = 0; i < 300 && !pressed; ++i) {
    w.advance(0.01);
    pressed = w.bump(0).pressed;
  }
  EXPECT_TRUE(pressed);
  EXPECT_NEAR(w.truth().robots[0].pose.x, 4 - 0.125 - 0.23, 0.03);
}

TEST(Collisions, BodyContactWithAnotherRobotCountsForBoth) {
  World w(test::room(6, "robots:\n  - {name: flo, kind: flo, pose: [2, 3, 0]}\n"
                        "  - {name: joh, kind: joh, pose: [3.5, 3, 90]}\n"));
  w.setWheelCommand(0, 6.0, 6.0);
  w.advance(5.0);
  const auto m = w.metrics();
  EXPECT_EQ(m.robots[0].collisions, 1);  // Flo's body hit Joh's side
  EXPECT_EQ(m.robots[1].collisions, 1);
}

}  // namespace
}  // namespace cleaning::sim

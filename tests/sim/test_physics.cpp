// The robots' bodies: commanded wheel speeds give the body speed and turn rate of a
// differential drive; a wheel-radius mismatch makes encoder odometry drift by the
// amount it should; a robot driven into a wall stops at it.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

constexpr double kR = 0.05, kTrack = 0.34;  // the default Yamabico-sized robot

World robotIn6mRoom(const std::string& robot_extra = "", const std::string& pose = "[3, 3, 0]") {
  return World(test::room(6, "robots:\n  - {name: flo, kind: flo, pose: " + pose + robot_extra + "}\n"));
}

TEST(Physics, StraightWheelSpeedGivesBodySpeed) {
  World w = robotIn6mRoom();
  w.setWheelCommand(0, 6.0, 6.0);  // 0.30 m/s
  w.advance(1.0);
  const Pose2 a = w.truth().robots[0].pose;
  w.advance(2.0);
  const auto t = w.truth().robots[0];
  const double v = std::hypot(t.pose.x - a.x, t.pose.y - a.y) / 2.0;
  EXPECT_NEAR(v, 6.0 * kR, 0.01 * 6.0 * kR);
  EXPECT_NEAR(t.speed_m_s, 0.30, 0.01);
  EXPECT_NEAR(t.pose.y, 3.0, 0.01);  // straight
  EXPECT_NEAR(w.wheel(0, Side::Left).velocity_rad_s, 6.0, 0.05);
  EXPECT_NEAR(w.wheel(0, Side::Right).velocity_rad_s, 6.0, 0.05);
  EXPECT_GT(w.wheel(0, Side::Left).position_rad, 6.0 * 2.9);  // accumulated, forward positive
}

TEST(Physics, OppositeWheelSpeedsGiveTurnRate) {
  World w = robotIn6mRoom();
  w.setWheelCommand(0, -3.0, 3.0);  // (vr - vl) / track = 0.3 / 0.34 rad/s, counter-clockwise
  w.advance(0.5);
  const double th0 = w.truth().robots[0].pose.theta;
  w.advance(1.0);
  const auto t = w.truth().robots[0];
  const double rate = std::remainder(t.pose.theta - th0, 2 * M_PI) / 1.0;
  const double expected = (3.0 * kR - -3.0 * kR) / kTrack;
  EXPECT_NEAR(rate, expected, 0.02 * expected);
  EXPECT_NEAR(t.turn_rate_rad_s, expected, 0.03 * expected);
  EXPECT_NEAR(t.pose.x, 3.0, 0.01);  // turning on the spot
  EXPECT_NEAR(t.pose.y, 3.0, 0.01);
}

TEST(Physics, ArcCombinesSpeedAndTurn) {
  World w = robotIn6mRoom();
  w.setWheelCommand(0, 4.0, 6.0);  // v = 0.25 m/s, omega = 0.1/0.34
  w.advance(0.5);
  const auto t = w.truth().robots[0];
  w.advance(1.0);
  const auto u = w.truth().robots[0];
  EXPECT_NEAR(u.speed_m_s, 5.0 * kR, 0.01);
  EXPECT_NEAR(std::remainder(u.pose.theta - t.pose.theta, 2 * M_PI), 2.0 * kR / kTrack, 0.01);
}

// Odometry with the nominal radius, from the encoders, as the robots compute it.
struct Odometry {
  double x = 0, y = 0, th = 0, last_l = 0, last_r = 0;
  void update(double l, double r) {
    const double dl = (l - last_l) * kR, dr = (r - last_r) * kR;
    last_l = l, last_r = r;
    const double d = (dl + dr) / 2, dth = (dr - dl) / kTrack;
    x += d * std::cos(th + dth / 2);
    y += d * std::sin(th + dth / 2);
    th += dth;
  }
};

TEST(Physics, WheelRadiusMismatchMakesOdometryDriftByTheConfiguredAmount) {
  const double mismatch = 0.02;  // left wheel 1% larger, right 1% smaller
  World w = robotIn6mRoom(", wheel_radius_mismatch: " + std::to_string(mismatch), "[1, 3, 0]");
  World exact = robotIn6mRoom("", "[1, 3, 0]");
  const double omega = 6.0, T = 8.0;
  Odometry odo, odo_exact;
  for (World* x : {&w, &exact}) x->setWheelCommand(0, omega, omega);
  for (int i = 0; i < static_cast<int>(T * 100); ++i) {
    w.advance(0.01);
    exact.advance(0.01);
    odo.update(w.wheel(0, Side::Left).position_rad, w.wheel(0, Side::Right).position_rad);
    odo_exact.update(exact.wheel(0, Side::Left).position_rad, exact.wheel(0, Side::Right).position_rad);
  }
  const Pose2 truth = w.truth().robots[0].pose;
  // Equal wheel speeds: odometry thinks it went straight; the body turned by
  // omega*T*(r_right - r_left)/track.
  const double phi = (w.wheel(0, Side::Left).position_rad + w.wheel(0, Side::Right).position_rad) / 2;
  const double expected_turn = phi * kR * (-mismatch) / kTrack;
  EXPECT_NEAR(odo.th, 0.0, 0.003);
  EXPECT_NEAR(truth.theta, expected_turn, 0.1 * std::abs(expected_turn));
  EXPECT_GT(std::abs(truth.theta - odo.th), 0.08);
  // Without a mismatch, odometry and truth agree closely: the heading exactly, the
  // distance to within the wheels' micro-slip on the carpet (under 1.2%).
  const Pose2 t2 = exact.truth().robots[0].pose;
  EXPECT_NEAR(t2.theta, odo_exact.th, 0.005);
  EXPECT_NEAR(t2.x - 1.0, odo_exact.x, 0.012 * odo_exact.x);
  EXPECT_LT(t2.x - 1.0, odo_exact.x);  // slip only ever loses distance
}

TEST(Physics, RobotDrivenIntoWallStopsAtIt) {
  World w = robotIn6mRoom();
  w.setWheelCommand(0, 8.0, 8.0);  // 0.4 m/s towards the east wall (inner face x = 5.95)
  w.advance(10.0);
  const auto t = w.truth().robots[0];
  EXPECT_NEAR(t.pose.x, 5.95 - 0.20, 0.02);  // front face against the wall
  EXPECT_NEAR(t.speed_m_s, 0.0, 0.02);
  EXPECT_NEAR(t.pose.y, 3.0, 0.05);
  const auto m = w.metrics();
  EXPECT_EQ(m.robots[0].collisions, 1);  // one sustained contact is one collision
  EXPECT_NEAR(m.robots[0].distance_m, 2.75, 0.05);
}

// What stands on the floor meets the tyre's outline, not the sphere that rolls (which
// reaches 0.17 + 0.05 m): a leg whose face is 0.20 m to the left of the axis is passed
// untouched by tyres 3 cm wide (their faces at 0.185 m), struck by the left wheel of tyres
// 8 cm wide (0.21 m), and passed again by those when wheels_touch_obstacles is false.
TEST(Physics, WhatStandsOnTheFloorMeetsTheTyresOutline) {
  struct Case {
    double wheel_width;
    bool touch;
    bool struck;
  };
  for (const Case k : {Case{0.03, true, false}, Case{0.08, true, true}, Case{0.08, false, false}}) {
    SCOPED_TRACE(testing::Message() << "wheel_width " << k.wheel_width << " touch " << k.touch);
    World w(test::room(6, std::string("physics: {wheels_touch_obstacles: ") + (k.touch ? "true" : "false") +
                              "}\npoles:\n  - {center: [4.0, 3.22], radius: 0.02}\n"
                              "robots:\n  - {name: flo, kind: flo, pose: [3, 3, 0], wheel_width: " +
                              std::to_string(k.wheel_width) + "}\n"));
    w.setWheelCommand(0, 6.0, 6.0);
    w.advance(6.0);
    const auto t = w.truth().robots[0];
    const auto& hits = w.collisions();
    if (k.struck) {
      ASSERT_GE(hits.size(), 1u);
      EXPECT_EQ(hits.front().part, "left wheel");
      EXPECT_NE(hits.front().other.find("pole"), std::string::npos) << hits.front().other;
    } else {
      EXPECT_TRUE(hits.empty()) << hits.front().part << " against " << hits.front().other;
      EXPECT_GT(t.pose.x, 4.5);
      EXPECT_NEAR(t.pose.y, 3.0, 0.01);
    }
  }
}

TEST(Physics, DisabledWheelsDoNotDrive) {
  World w = robotIn6mRoom();
  w.setWheelCommand(0, 6.0, 6.0);
  w.setWheelEnabled(0, false, false);
  w.advance(1.0);
  EXPECT_NEAR(w.truth().robots[0].pose.x, 3.0, 0.005);
}

}  // namespace
}  // namespace cleaning::sim

// The wall filter against numbers worked by hand (see the comments) and against a
// noise-free straight wall.
#include <gtest/gtest.h>

#include <cmath>

#include "robots/flo/wall_filter.hpp"

namespace {

using flo::WallFilter;
using flo::WallFilterConfig;

TEST(WallFilter, StateFromTwoWhiskers) {
  // d_f = 0.10, d_r = 0.12: psi = atan(0.02 / 0.24) = 0.0831412 rad (turned towards the
  // wall: the front whisker is shorter); d = cos(psi) * (0.11 + 0.18) = 0.28899827 m.
  const auto x = WallFilter::from_whiskers(0.10, 0.12, WallFilterConfig{});
  EXPECT_NEAR(x(1), 0.0831412, 1e-7);
  EXPECT_NEAR(x(0), 0.28899827, 1e-8);
  // And back through the measurement model.
  WallFilter f;
  f.set(x, WallFilter::Mat::Identity());
  EXPECT_NEAR(f.expected(0.12), 0.10, 1e-12);
  EXPECT_NEAR(f.expected(-0.12), 0.12, 1e-12);
}

TEST(WallFilter, PredictMovesAlongTheModel) {
  // d = 0.3, psi = 0.1, v = 0.2, w = 0.5, dt = 0.1:
  // d' = 0.3 - 0.2 * sin(0.1) * 0.1 = 0.2980033; psi' = 0.15.
  WallFilter f;
  f.set(WallFilter::Vec(0.3, 0.1), WallFilter::Mat::Identity() * 1e-4);
  f.predict(0.2, 0.5, 0.1);
  EXPECT_NEAR(f.distance(), 0.2980033, 1e-7);
  EXPECT_NEAR(f.angle(), 0.15, 1e-12);
  // P'(0,1) = F P F^T: -v cos(psi) dt * P(1,1) = -0.02 * 0.9950042 * 1e-4 = -1.990008e-6.
  EXPECT_NEAR(f.covariance()(0, 1), -1.990008e-6, 1e-11);
  EXPECT_GT(f.covariance()(1, 1), 1e-4);  // grows
}

TEST(WallFilter, OneWhiskerUpdateWorkedByHand) {
  // x = (0.30, 0), P = diag(0.01, 0.09), r = 4e-6. Front whisker (x = 0.12) measures 0.11,
  // expected 0.30 - 0.18 = 0.12: innovation -0.01. H = [1, -0.12];
  // S = 0.01 + 0.0144 * 0.09 + 4e-6 = 0.0113; K = [0.01, -0.0108] / 0.0113.
  WallFilterConfig c;
  c.r_whisker = 4e-6;
  WallFilter f(c);
  WallFilter::Mat P = WallFilter::Mat::Zero();
  P(0, 0) = 0.01;
  P(1, 1) = 0.09;
  f.set(WallFilter::Vec(0.30, 0.0), P);
  ASSERT_TRUE(f.update_whisker(0.12, 0.11));
  EXPECT_NEAR(f.distance(), 0.30 - 0.01 * 0.01 / 0.0113, 1e-12);  // 0.2911504
  EXPECT_NEAR(f.angle(), 0.01 * 0.0108 / 0.0113, 1e-12);          // 0.0095575: towards the wall
  // P' = (I - K H) P: P'(0,0) = 0.01 * (1 - 0.01 / 0.0113) = 0.0011504.
  EXPECT_NEAR(f.covariance()(0, 0), 0.01 * (1 - 0.01 / 0.0113), 1e-12);
}

TEST(WallFilter, ConvergesOnAStraightWallFromAWrongStart) {
  // Flo drives at 0.2 m/s, turning slowly; the wall is truly at d(t) with psi(t).
  WallFilter f;
  f.set(WallFilter::Vec(0.20, -0.2), WallFilter::Mat::Identity() * 0.01);
  double d = 0.30, psi = 0.05;
  const double v = 0.2, w = -0.02, dt = 0.01;
  const WallFilterConfig c;
  for (int i = 0; i < 300; ++i) {
    d -= v * std::sin(psi) * dt;
    psi += w * dt;
    f.predict(v, w, dt);
    const double hf = (d - c.front_x * std::sin(psi) - c.mount_y * std::cos(psi)) / std::cos(psi);
    const double hr = (d - c.rear_x * std::sin(psi) - c.mount_y * std::cos(psi)) / std::cos(psi);
    f.update(true, hf, true, hr);
  }
  EXPECT_NEAR(f.distance(), d, 1e-4);
  EXPECT_NEAR(f.angle(), psi, 1e-3);
}

TEST(WallFilter, AJumpInBothWhiskersStartsAgainFromThem) {
  // A new wall (an inner corner turned): both readings far outside the gate re-initialise.
  WallFilter f;
  f.update(true, 0.11, true, 0.11);
  ASSERT_TRUE(f.valid());
  EXPECT_NEAR(f.distance(), 0.29, 1e-9);
  for (int i = 0; i < 50; ++i) f.update(true, 0.11, true, 0.11);  // confident now
  for (int i = 1; i < f.config().restart_after; ++i) {
    f.update(true, 0.03, true, 0.03);
    EXPECT_NEAR(f.distance(), 0.29, 0.002) << "restarted after " << i;  // not yet: two legs at once
  }
  f.update(true, 0.03, true, 0.03);
  EXPECT_NEAR(f.distance(), 0.21, 1e-9);
  EXPECT_NEAR(f.angle(), 0.0, 1e-9);
}

TEST(WallFilter, TwoLegsUnderBothWhiskersAtOnceAreNoNewWall) {
  // A few updates with both whiskers on legs nearer than the wall, then the wall again.
  WallFilter f;
  for (int i = 0; i < 50; ++i) f.update(true, 0.11, true, 0.11);
  for (int i = 0; i < 5; ++i) f.update(true, 0.05, true, 0.04);
  EXPECT_NEAR(f.distance(), 0.29, 0.002);
  EXPECT_TRUE(f.update_whisker(0.12, 0.11));  // the wall is where it was
}

TEST(WallFilter, NeedsBothWhiskersToStart) {
  WallFilter f;
  f.update(true, 0.1, false, 0.25);
  EXPECT_FALSE(f.valid());
}

}  // namespace

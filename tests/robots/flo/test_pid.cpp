// The PID against numbers worked by hand.
#include <gtest/gtest.h>

#include "robots/flo/pid.hpp"

namespace {

TEST(Pid, ProportionalIntegralDerivative) {
  flo::Pid pid({2.0, 0.5, 1.0, -10, 10, 1e9});
  // e = 0.1, de = -0.2, dt = 0.1: I = 0.01; u = 0.2 + 0.005 - 0.2 = 0.005.
  EXPECT_NEAR(pid.update(0.1, -0.2, 0.1), 0.005, 1e-12);
  // e = 0.1, de = 0: I = 0.02; u = 0.2 + 0.01 = 0.21.
  EXPECT_NEAR(pid.update(0.1, 0.0, 0.1), 0.21, 1e-12);
  EXPECT_NEAR(pid.integral(), 0.02, 1e-12);
  pid.reset();
  EXPECT_EQ(pid.integral(), 0.0);
}

TEST(Pid, ClampsAndDoesNotWindUp) {
  flo::Pid pid({10.0, 1.0, 0.0, -1.5, 1.5, 1e9});
  // e = 1: 10 + I saturates at 1.5; the integral must not grow while saturated upwards.
  for (int i = 0; i < 100; ++i) EXPECT_EQ(pid.update(1.0, 0.0, 0.1), 1.5);
  EXPECT_EQ(pid.integral(), 0.0);
  // Error of the other sign while saturated below integrates (it unwinds).
  flo::Pid p2({10.0, 1.0, 0.0, -1.5, 1.5, 1e9});
  EXPECT_EQ(p2.update(-1.0, 0.0, 0.1), -1.5);
  EXPECT_EQ(p2.integral(), 0.0);
  EXPECT_NEAR(p2.update(0.01, 0.0, 0.1), 0.1 + 0.001, 1e-12);  // in range: integrates
}

TEST(Pid, IntegralLimit) {
  flo::Pid pid({0.0, 1.0, 0.0, -10, 10, 0.05});
  for (int i = 0; i < 100; ++i) pid.update(1.0, 0.0, 0.01);
  EXPECT_NEAR(pid.integral(), 0.05, 1e-12);
  EXPECT_NEAR(pid.update(0.0, 0.0, 0.01), 0.05, 1e-12);
}

}  // namespace

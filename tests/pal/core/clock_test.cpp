#include <gtest/gtest.h>

#include "pal/posix/wall_clock.hpp"
#include "pal/simtime/sim_clock.hpp"

TEST(WallClock, StartsNearZeroAndAdvances) {
  pal::WallClock c;
  const int64_t t0 = c.now_us();
  EXPECT_GE(t0, 0);
  EXPECT_LT(t0, 100000);
  c.sleep_until(t0 + 20000);
  const int64_t t1 = c.now_us();
  EXPECT_GE(t1 - t0, 20000);
  EXPECT_LT(t1 - t0, 200000);
  EXPECT_FALSE(c.is_sim());
}

TEST(WallClock, SleepUntilThePastReturnsAtOnce) {
  pal::WallClock c;
  const int64_t t0 = c.now_us();
  c.sleep_until(t0 - 1000000);
  EXPECT_LT(c.now_us() - t0, 5000);
}

TEST(SimClock, FollowsWhatIsSet) {
  pal::SimClock c;
  EXPECT_TRUE(c.is_sim());
  EXPECT_EQ(c.now_us(), 0);
  c.set(1234567);
  EXPECT_EQ(c.now_us(), 1234567);
  EXPECT_DOUBLE_EQ(c.now_s(), 1.234567);
}

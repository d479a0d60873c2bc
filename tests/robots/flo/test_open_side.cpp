// Leaving an island of furniture towards the sonar's most open side (open_side.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "robots/flo/open_side.hpp"

namespace {

// Flo's sonar: eight directions, 45 deg apart, counter-clockwise from ahead.
std::vector<double> eight() {
  std::vector<double> a;
  for (int i = 0; i < 8; ++i) a.push_back(2 * M_PI * i / 8);
  return a;
}

TEST(OpenSide, TurnsRightTowardsTheLongestRangeFromAQuarterRoundToBehind) {
  //              ahead  45L  90L  135L  behind 135R  90R  45R
  std::vector<double> r{4.0, 4.0, 4.0, 4.0, 0.8, 2.5, 0.6, 0.9};
  EXPECT_NEAR(flo::turn_right_towards_open(eight(), r, M_PI / 2), 3 * M_PI / 4, 1e-9);
  r = {4.0, 4.0, 4.0, 4.0, 3.0, 0.5, 0.6, 0.9};
  EXPECT_NEAR(flo::turn_right_towards_open(eight(), r, M_PI / 2), M_PI, 1e-9);
  r = {4.0, 4.0, 4.0, 4.0, 0.3, 0.5, 0.6, 1.9};
  EXPECT_NEAR(flo::turn_right_towards_open(eight(), r, M_PI / 2), M_PI / 4, 1e-9);
}

TEST(OpenSide, NeverTurnsLeftOrStraightOnAndTiesGoToTheLargerTurn) {
  // Ahead and to the left are open, but that is where the island is followed round.
  std::vector<double> r{5.0, 5.0, 5.0, 5.0, 1.0, 1.0, 1.0, 1.0};
  EXPECT_NEAR(flo::turn_right_towards_open(eight(), r, M_PI / 2), M_PI, 1e-9);
  r = {5.0, 5.0, 5.0, 5.0, 1.0, 1.0, 1.0, 1.04};  // 45R within the margin of behind: behind
  EXPECT_NEAR(flo::turn_right_towards_open(eight(), r, M_PI / 2), M_PI, 1e-9);
  r = {5.0, 5.0, 5.0, 5.0, 1.0, 1.0, 1.0, 1.06};  // beyond it: 45R
  EXPECT_NEAR(flo::turn_right_towards_open(eight(), r, M_PI / 2), M_PI / 4, 1e-9);
}

TEST(OpenSide, WithoutASonarDirectionOnTheRightTheFallback) {
  EXPECT_EQ(flo::turn_right_towards_open({0.0, M_PI / 2}, {3.0, 3.0}, 1.25), 1.25);
  EXPECT_EQ(flo::turn_right_towards_open({}, {}, 1.25), 1.25);
}

}  // namespace

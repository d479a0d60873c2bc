// The stuck-whisker monitor on scripted readings.
#include <gtest/gtest.h>

#include "robots/flo/whisker_monitor.hpp"

namespace {

flo::Whisker touching(double d) { return {d, 0.25, (0.25 - d) / 0.25}; }

TEST(WhiskerMonitor, AFrozenWhiskerWhileTheOtherMovesLosesConfidence) {
  flo::WhiskerMonitor m;
  double t = 0;
  // Both feel a wall; the rear is jammed at 0.11 m while the front's reading grows by
  // 0.4 mm a tick (Flo turning away at an outer corner): 3 cm after 75 ticks.
  for (int i = 0; i < 50; ++i, t += 0.01) m.update(t, touching(0.11 + 1e-4 * (i % 2)), touching(0.11 + 1e-4 * ((i + 1) % 2)), 0);
  EXPECT_EQ(m.confidence(0), 1.0);
  EXPECT_EQ(m.confidence(1), 1.0);
  const double t0 = t;
  double fell_at = -1;
  for (int i = 0; i < 200; ++i, t += 0.01) {
    m.update(t, touching(0.11 + 4e-4 * i), touching(0.11), 0);
    if (fell_at < 0 && !m.healthy(1)) fell_at = t - t0;
  }
  EXPECT_EQ(m.confidence(0), 1.0);
  EXPECT_EQ(m.confidence(1), 0.0);
  // Frozen 0.5 s and 3 cm of the other's change (0.75 s), then half of fall_s (0.25 s).
  EXPECT_NEAR(fell_at, 1.0, 0.03);
  // It moves again: confidence recovers over recover_s (5 s).
  for (int i = 0; i < 600; ++i, t += 0.01) m.update(t, touching(0.11), touching(0.11 + 1e-4 * (i % 2)), 0);
  EXPECT_EQ(m.confidence(1), 1.0);
}

TEST(WhiskerMonitor, SteadyReadingsOnAStraightWallAreNotAFault) {
  // Tracking a straight wall perfectly: both readings constant, no turn.
  flo::WhiskerMonitor m;
  for (int i = 0; i < 1000; ++i) m.update(0.01 * i, touching(0.11), touching(0.11), 0.0);
  EXPECT_EQ(m.confidence(0), 1.0);
  EXPECT_EQ(m.confidence(1), 1.0);
}

TEST(WhiskerMonitor, AFrozenWhiskerWhileFloTurnsIsAFault) {
  flo::WhiskerMonitor m;
  double th = 0;
  for (int i = 0; i < 200; ++i, th += 0.005) m.update(0.01 * i, touching(0.11 + 1e-5 * (i % 2)), touching(0.08), th);
  EXPECT_TRUE(m.healthy(0));
  EXPECT_FALSE(m.healthy(1));
}

TEST(WhiskerMonitor, AFreeWhiskerReadsItsLengthByDesign) {
  flo::WhiskerMonitor m;
  for (int i = 0; i < 300; ++i) m.update(0.01 * i, touching(0.05 + 1e-3 * i), {0.25, 0.25, 0.0}, 0.01 * i);
  EXPECT_EQ(m.confidence(1), 1.0);
}

}  // namespace

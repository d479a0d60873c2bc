// Flo's pose carried on from a sighting by its odometry (robots/joh/flo_reckoning.hpp), in
// Joh's perception (a pile Flo reports unseen) and in its network (RejoinFlo).
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "robots/joh/brain.hpp"
#include "robots/joh/flo_reckoning.hpp"
#include "robots/joh/perception.hpp"

namespace {

using namespace joh;
using namespace joh::testing;

// Flo in its own odometry frame: 0.2 m/s along x for 10 s, a quarter turn on the spot at
// 1 rad/s, then 0.2 m/s along y.
Pose flo_path(double t) {
  const double turn_end = 10.0 + M_PI / 2;
  if (t <= 10.0) return {0.2 * t, 0.0, 0.0};
  if (t <= turn_end) return {2.0, 0.0, t - 10.0};
  return {2.0, 0.2 * (t - turn_end), M_PI / 2};
}
// Flo's odometry frame in Joh's.
const Pose kLink{2.0, -1.0, 0.7};

void expect_pose(const Pose& got, const Pose& want, double tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(wrap(got.theta - want.theta), 0.0, tol);
}

// Flo's odometry each second from 0 to `until`, seen by Joh every 0.1 s in [from, to].
FloReckoning reckoning_seen(double from, double to, double until, FloReckoningConfig c = {}) {
  FloReckoning r(c);
  for (int k = 0; k <= static_cast<int>(until); ++k) r.add_odometry(k, flo_path(k));
  for (double t = from; t <= to + 1e-9; t += 0.1) r.add_sighting(t, compose(kLink, flo_path(t)));
  return r;
}

TEST(FloReckoning, FlosTravelTiesTheFramesAndCarriesFloOn) {
  const FloReckoning r = reckoning_seen(0.0, 10.0, 60.0);
  const auto l = r.link();
  ASSERT_TRUE(l.has_value());
  expect_pose(l->flo_to_joh, kLink, 1e-9);
  EXPECT_NEAR(l->last_sighting_t, 10.0, 1e-9);
  // 30 s later, round the turn and on, unseen: where its odometry says, in Joh's frame.
  expect_pose(*r.flo_at(40.0), compose(kLink, flo_path(40.0)), 1e-9);
  // Used until max_age_s (60 s) after the last sighting.
  EXPECT_TRUE(r.flo_at(60.0).has_value());
  EXPECT_FALSE(r.flo_at(70.5).has_value());
}

TEST(FloReckoning, NoLinkFromFloTurningOnTheSpot) {
  // Seen only while it turns at its dump: no travel, so no rotation between the frames.
  const FloReckoning r = reckoning_seen(10.1, 11.5, 30.0);
  EXPECT_FALSE(r.link().has_value());
  EXPECT_FALSE(r.flo_at(20.0).has_value());
}

TEST(FloReckoning, ASpellWithTooLittleTravelLeavesTheLastLink) {
  FloReckoning r = reckoning_seen(0.0, 10.0, 60.0);
  // At 40-41 s Flo is seen 0.2 m apart (below min_baseline_m), the travel spell long gone
  // (spell_s 15): the link is the old one, from its last sighting at 10 s. A wrong sighting
  // then (1 m off) does not move it.
  for (double t = 40.0; t <= 41.0 + 1e-9; t += 0.1) {
    Pose p = compose(kLink, flo_path(t));
    p.x += 1.0;
    r.add_sighting(t, p);
  }
  const auto l = r.link();
  ASSERT_TRUE(l.has_value());
  expect_pose(l->flo_to_joh, kLink, 1e-9);
  EXPECT_NEAR(l->last_sighting_t, 10.0, 1e-9);
}

// The finder's mistakes: a spell of Flo's straight run (0-10 s) whose last sightings are of
// something else 2 m off. Tied by the spell's first and last sightings the frames turned by
// 11 degrees (atan(2 / 10)), putting Flo 2 m off 30 s later; the fit drops them.
TEST(FloReckoning, FalseSightingsInASpellAreDroppedAndDoNotTurnTheFrames) {
  FloReckoning r({});
  for (int k = 0; k <= 60; ++k) r.add_odometry(k, flo_path(k));
  int wrong = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    Pose p = compose(kLink, flo_path(t));
    if (k >= 98) p.y += 2.0, ++wrong;  // the last three
    r.add_sighting(t, p);
  }
  ASSERT_EQ(wrong, 3);
  const auto l = r.link();
  ASSERT_TRUE(l.has_value());
  expect_pose(l->flo_to_joh, kLink, 1e-9);
  EXPECT_EQ(l->rejected, 3u);
  EXPECT_EQ(l->sightings, 98u);
  EXPECT_NEAR(l->last_sighting_t, 9.7, 1e-9);  // the last that agreed
  expect_pose(*r.flo_at(40.0), compose(kLink, flo_path(40.0)), 1e-9);
}

// Sightings that scatter (the finder's noise, here 5 cm either way) are fitted, not
// dropped: the link is the least-squares one, within a centimetre and a degree.
TEST(FloReckoning, NoisySightingsAreFittedNotDropped) {
  FloReckoning r({});
  for (int k = 0; k <= 30; ++k) r.add_odometry(k, flo_path(k));
  int i = 0;
  for (double t = 0.0; t <= 10.0 + 1e-9; t += 0.1, ++i) {
    Pose p = compose(kLink, flo_path(t));
    p.x += (i % 2 ? 0.05 : -0.05), p.y += (i % 3 == 0 ? 0.05 : -0.025);
    r.add_sighting(t, p);
  }
  const auto l = r.link();
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->rejected, 0u);
  EXPECT_NEAR(l->flo_to_joh.x, kLink.x, 0.01);
  EXPECT_NEAR(l->flo_to_joh.y, kLink.y, 0.01);
  EXPECT_NEAR(wrap(l->flo_to_joh.theta - kLink.theta), 0.0, 0.0175);
}

// A spell in which no three sightings agree (each one far from the others): no link.
TEST(FloReckoning, ASpellWithoutThreeAgreeingSightingsMakesNoLink) {
  FloReckoning r({});
  for (int k = 0; k <= 30; ++k) r.add_odometry(k, flo_path(k));
  for (int k = 0; k <= 10; ++k) {
    Pose p = compose(kLink, flo_path(k));
    p.x += (k % 2 ? 1.0 : -1.0) * k, p.y += 0.7 * k * k;
    r.add_sighting(k, p);
  }
  EXPECT_FALSE(r.link().has_value());
}

TEST(FloReckoning, AfterItsLastReportFloIsKeptOnlyMaxGapLonger) {
  const FloReckoning r = reckoning_seen(0.0, 10.0, 20.0);  // reports end at 20 s
  expect_pose(*r.flo_at(21.0), compose(kLink, flo_path(20.0)), 1e-9);  // its last report
  EXPECT_FALSE(r.flo_at(23.0).has_value());                            // max_gap_s 2.5
}

TEST(FloReckoning, OldReportsAreIgnoredAndOffMeansNever) {
  FloReckoning r = reckoning_seen(0.0, 10.0, 20.0);
  const auto n = r.odometry_samples();
  r.add_odometry(5.0, {9, 9, 0});  // older than the last: a late copy
  EXPECT_EQ(r.odometry_samples(), n);
  expect_pose(*r.flo_at(5.0), compose(kLink, flo_path(5.0)), 1e-9);
  FloReckoningConfig off;
  off.on = false;
  EXPECT_FALSE(reckoning_seen(0.0, 10.0, 20.0, off).flo_at(15.0).has_value());
}

// Perception: Joh stands at its origin facing +x; Flo, 1 m ahead, drives across from its
// right to its left at 0.2 m/s for 10 s (seen), then turns and drives on out of view; at
// 40 s it reports a pile 0.25 m behind it. Flo's odometry frame in Joh's: (1, -1, pi/2).
struct UnseenPile {
  static constexpr double kReport = 40.0;
  explicit UnseenPile(JohConfig c) : per(c) {
    const Pose link{1.0, -1.0, M_PI / 2};
    // Joh's odometry each 10 ms, Flo's each second, sightings each 0.1 s for 10 s (as they
    // come: Joh keeps its own odometry for a few seconds only).
    for (int k = 0; k <= 4600; ++k) {
      const double t = k * 0.01;
      per.on_odometry(k * 10'000, {0, 0, 0});
      if (k % 100 == 0) {
        const Pose o = flo_path(t);
        per.on_radio("flo_odo", odo_bytes(o.x, o.y, o.theta), k * 10'000, t + 0.05);
      }
      if (k % 10 == 0 && t <= 10.0) {
        const Pose f = compose(link, flo_path(t));
        per.on_flo(flo_seen(k * 10'000, f.x, f.y, f.theta), t);
      }
    }
    per.update(kReport);
    per.on_radio("pile", pile_bytes(-0.25f, 0.0f), static_cast<int64_t>(kReport * 1e6), kReport);
    per.update(kReport + c.place_wait_s + 0.1);
    expected = compose(compose(link, flo_path(kReport)), Point{-0.25, 0.0});
  }
  Perception per;
  Point expected;
};

TEST(Perception, APileReportedUnseenIsPlacedByFlosOdometry) {
  UnseenPile u(config());
  EXPECT_EQ(u.per.flo_odometry_msgs, 47);
  EXPECT_EQ(u.per.piles_placed, 0);  // not seen made
  EXPECT_EQ(u.per.piles_unplaced, 0);
  ASSERT_EQ(u.per.piles_reckoned, 1);
  const PileEstimate* p = u.per.pile();
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(p->reckoned);
  // Flo's odometry goes as float32: within a millimetre.
  EXPECT_NEAR(p->p.x, u.expected.x, 1e-3);
  EXPECT_NEAR(p->p.y, u.expected.y, 1e-3);
  EXPECT_EQ(u.per.take_new_piles().size(), 1u);
}

TEST(Perception, WithoutReckonedPilesAnUnseenReportIsForTheSearch) {
  JohConfig c = config();
  c.reckon.piles = false;
  UnseenPile u(c);
  EXPECT_EQ(u.per.piles_reckoned, 0);
  EXPECT_EQ(u.per.piles_unplaced, 1);
  EXPECT_EQ(u.per.pile(), nullptr);
}

TEST(Perception, AMalformedOdometryReportIsNamedAndIgnored) {
  Perception per(config());
  EXPECT_EQ(per.on_radio("flo_odo", {1, 2, 3}, 1'000'000, 1.0), "Flo's odometry of 3 bytes (expected 12 finite): ignored");
  EXPECT_EQ(per.flo_odometry_msgs, 0);
  EXPECT_EQ(per.reckoning().odometry_samples(), 0u);
}

// The network: Flo seen travelling, then out of view: RejoinFlo steers to where its
// odometry says it is; with reckoning off Joh wanders.
struct Outcome {
  std::string active;
  Command cmd;
};
Outcome after_flo_leaves_view(JohConfig c, bool dump = false) {
  Brain brain(c, source("config/networks/joh.yaml"));
  Sensors s;
  const Pose link{1.5, -1.0, M_PI / 2};  // Flo crosses 1.5 m ahead, right to left
  std::string active;
  Command cmd;
  for (int k = 1; k <= 1600; ++k) {
    s.t = k * 0.01;
    s.utime = static_cast<int64_t>(k) * 10'000;
    if (k % 100 == 0) {
      brain.perception().on_free_space(all_free(c, s.utime), s.t);
      const Pose o = flo_path(s.t);
      brain.perception().on_radio("flo_odo", odo_bytes(o.x, o.y, o.theta), s.utime, s.t);
    }
    if (k % 10 == 0 && s.t <= 10.0) {
      const Pose f = compose(link, flo_path(s.t));
      brain.perception().on_flo(flo_seen(s.utime, f.x, f.y, f.theta), s.t);
    }
    if (dump && k == 1400) brain.perception().on_radio("dump_start", {}, s.utime, s.t);
    cmd = brain.step(s);
    active = brain.active();
  }
  return {active, cmd};
}

TEST(JohNetworkReckoning, FloOutOfViewIsRejoinedWhereItsOdometrySaysItIs) {
  // At 16 s Flo is 1.2 m off, 58 degrees to Joh's left (where its odometry says): Joh turns
  // left to it, vacuum on.
  const auto r = after_flo_leaves_view(config());
  EXPECT_EQ(r.active, "RejoinFlo");
  EXPECT_GT(r.cmd.w, 0.5);
  EXPECT_GT(r.cmd.tool, 1.0);
  JohConfig off = config();
  off.reckon.on = false;
  EXPECT_EQ(after_flo_leaves_view(off).active, "Wander");
  JohConfig no_rejoin = config();
  no_rejoin.reckon.rejoin = false;  // reckoned, but not followed
  EXPECT_EQ(after_flo_leaves_view(no_rejoin).active, "Wander");
}

TEST(JohNetworkReckoning, ADumpOutOfViewIsLookedForWhereFlosOdometrySaysItIs) {
  // Flo announces a dump at 14 s, unseen since 10 s; with flo.known_s 1 s that sighting is
  // too old to aim at, so without the reckoning LookForFlo makes its slow circle
  // (scan_rad_s); with it, it servoes on the reckoned pose (58 degrees left), vacuum off.
  JohConfig c = config();
  c.flo_known_s = 1.0;
  const auto r = after_flo_leaves_view(c, true);
  EXPECT_EQ(r.active, "LookForFlo");
  EXPECT_GT(r.cmd.w, c.flo_scan_rad_s + 0.3);
  EXPECT_EQ(r.cmd.tool, 0.0);
  for (const bool on : {false, true}) {
    c.reckon.on = on;
    c.reckon.look = !on;  // off altogether, or reckoned but not looked for there
    const auto off = after_flo_leaves_view(c, true);
    EXPECT_EQ(off.active, "LookForFlo");
    EXPECT_DOUBLE_EQ(off.cmd.w, c.flo_scan_rad_s);
  }
}

}  // namespace

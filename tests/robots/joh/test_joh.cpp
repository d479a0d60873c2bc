// Joh's logic against worked numbers: geometry and the section 2 pile placement, the
// odometry history, steering, perception of vision results (image to floor with Joh's
// camera), and the network's rules on scripted inputs (which CM runs when).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "robots/joh/brain.hpp"
#include "robots/joh/geometry.hpp"
#include "robots/joh/look_map.hpp"
#include "robots/joh/steer.hpp"
#include "tests/robots/joh/fixtures.hpp"

namespace {

using namespace joh;
using namespace joh::testing;




TEST(Geometry, ComposeAndBack) {
  const Pose a{1.0, 2.0, M_PI / 2};
  const Point p = compose(a, Point{1.0, 0.0});  // 1 m ahead of a robot facing +y
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 3.0, 1e-12);
  const Point q = to_local(a, p);
  EXPECT_NEAR(q.x, 1.0, 1e-12);
  EXPECT_NEAR(q.y, 0.0, 1e-12);
  const Pose b = compose(a, Pose{0.5, 0.0, M_PI});
  EXPECT_NEAR(b.x, 1.0, 1e-12);
  EXPECT_NEAR(b.y, 2.5, 1e-12);
  EXPECT_NEAR(std::abs(b.theta), M_PI / 2, 1e-12);
}

TEST(Geometry, PilePlacedInOdometry) {
  // Joh at (2, 1) facing +x in its odometry; the vision server sees Flo 2 m ahead, 1 m to
  // the left, facing back at Joh (heading pi); Flo reports the pile 0.3 m behind it.
  const Pose joh{2.0, 1.0, 0.0};
  const Pose flo = compose(joh, Pose{2.0, 1.0, M_PI});
  const Point pile = place_pile(flo, {-0.3, 0.0});
  EXPECT_NEAR(pile.x, 4.3, 1e-12);  // behind Flo, which faces -x: further along +x
  EXPECT_NEAR(pile.y, 2.0, 1e-12);
}

TEST(OdometryHistory, InterpolatesAndRefusesFarOutside) {
  OdometryHistory h(5.0);
  h.add(1'000'000, {0, 0, 0});
  h.add(2'000'000, {1, 0, 0.2});
  const auto m = h.at(1'250'000);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->x, 0.25, 1e-12);
  EXPECT_NEAR(m->theta, 0.05, 1e-12);
  EXPECT_TRUE(h.at(2'100'000));      // within slack: the newest
  EXPECT_FALSE(h.at(3'000'000));     // too far in the future
  EXPECT_FALSE(h.at(500'000));       // older than the history
  h.add(8'000'000, {2, 0, 0});       // the first samples fall out (kept 5 s)
  EXPECT_FALSE(h.at(1'250'000));
}

TEST(Steer, StraightWhenClearTurnsAwayFromAWall) {
  const JohConfig c = config();
  const Steer open = steer({}, 0.0, 0.25, c);
  EXPECT_NEAR(open.w, 0.0, 1e-12);
  EXPECT_NEAR(open.v, 0.25, 1e-12);
  // A wall 0.6 m ahead: it turns hard along it, hardly moving on.
  std::vector<Point> wall;
  for (double y = -3; y <= 3; y += 0.05) wall.push_back({0.6, y});
  const Steer along = steer(wall, 0.0, 0.25, c);
  EXPECT_FALSE(along.blocked);
  EXPECT_NEAR(std::abs(along.w), c.max_turn, 1e-12);
  EXPECT_LT(along.v, 0.02);
  // In a box (walls 0.45 m ahead and to both sides): nothing is open: turn on the spot.
  wall.clear();
  for (double y = -0.45; y <= 0.45; y += 0.05) wall.push_back({0.45, y});
  for (double x = -3; x <= 0.45; x += 0.05) wall.push_back({x, 0.45}), wall.push_back({x, -0.45});
  const Steer blocked = steer(wall, 0.0, 0.25, c);
  EXPECT_TRUE(blocked.blocked);
  EXPECT_EQ(blocked.v, 0.0);
  EXPECT_NE(blocked.w, 0.0);
  // An obstacle 1 m ahead, slightly left: it steers right of it.
  const Steer right = steer({{1.0, 0.05}, {1.0, 0.15}}, 0.0, 0.25, c);
  EXPECT_LT(right.w, 0.0);
  // Sonar: an echo at 0.2 m straight ahead is a point 0.4 m ahead (ring radius 0.2).
  SonarScan s{true, {0.0}, {0.2}, 3.0, 0.2};
  const auto pts = sonar_points(s);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_NEAR(pts[1].x, 0.4, 1e-12);
  EXPECT_NEAR(clearance(pts, 0.0, c.half_width), 0.4 * std::cos(0.17), 1e-9);
}

// The turn guard's set-up in the Steer tests: the box's corners and margin, and eight beams
// round the ring (ahead, then counter-clockwise), all at max range.
JohConfig guard_config() {
  JohConfig c = config();
  c.turn_corner_m = 0.29, c.turn_margin_m = 0.05, c.turn_away_speed = 0.1;
  return c;
}
SonarScan clear_ring() {
  return {true, {0, M_PI / 4, M_PI / 2, 3 * M_PI / 4, M_PI, 5 * M_PI / 4, 3 * M_PI / 2, 7 * M_PI / 4},
          std::vector<double>(8, 3.0), 3.0, 0.2};
}

TEST(Steer, ATurnWaitsForWhatStandsBesideAndJohMovesStraightAwayFirst) {
  JohConfig c = guard_config();
  auto scan = [&](int k, double r) {
    SonarScan s = clear_ring();
    if (k >= 0) s.range[static_cast<std::size_t>(k)] = r;
    return s;
  };
  // Nothing near: the command as it was.
  auto g = turn_guard(scan(-1, 0), 0.0, 0.8, c);
  EXPECT_FALSE(g.held);
  EXPECT_EQ(g.w, 0.8);
  // A person 0.05 m from the ring at the front left (45 deg): 0.25 m from the centre, inside
  // the corners' sweep. A left turn (the front left corner towards it) waits while Joh
  // backs straight away; a right turn swings that corner away and goes ahead.
  g = turn_guard(scan(1, 0.05), 0.0, 0.8, c);
  EXPECT_TRUE(g.held);
  EXPECT_EQ(g.w, 0.0);
  EXPECT_DOUBLE_EQ(g.v, -0.1);
  EXPECT_FALSE(turn_guard(scan(1, 0.05), 0.0, -0.8, c).held);
  // Behind on the right (225 deg): a left turn swings the rear right corner into it, so it
  // waits and Joh drives on, forwards; a right turn goes ahead.
  g = turn_guard(scan(5, 0.05), 0.0, 0.8, c);
  EXPECT_TRUE(g.held);
  EXPECT_DOUBLE_EQ(g.v, 0.1);
  EXPECT_FALSE(turn_guard(scan(5, 0.05), 0.0, -0.8, c).held);
  // Beside the axle (90 deg) either turn waits. With a wall 0.1 m behind too, there is no
  // way back: it stands.
  EXPECT_TRUE(turn_guard(scan(2, 0.05), 0.0, -0.8, c).held);
  auto boxed = scan(1, 0.05);
  boxed.range[4] = 0.1;
  g = turn_guard(boxed, 0.0, 0.8, c);
  EXPECT_TRUE(g.held);
  EXPECT_EQ(g.v, 0.0);
  EXPECT_DOUBLE_EQ(g.w, -0.8);  // the turn that frees the corner instead
  // Beside the axle, whichever way along the axis is open for the box: forwards first, and
  // back when the front is shut (Joh stood still for 700 s beside a desk leg at 90 degrees
  // of team seed 2, the echo's beam closing both ways of steering's wider corridor).
  g = turn_guard(scan(2, 0.05), 0.0, 0.8, c);
  EXPECT_TRUE(g.held);
  EXPECT_EQ(g.w, 0.0);
  EXPECT_DOUBLE_EQ(g.v, 0.1);
  auto nose = scan(2, 0.05);
  nose.range[0] = 0.05;
  g = turn_guard(nose, 0.0, 0.8, c);
  EXPECT_EQ(g.w, 0.0);
  EXPECT_DOUBLE_EQ(g.v, -0.1);
  // With both ways shut it does not stand for ever: the turn asked, slowly.
  auto shut = nose;
  shut.range[4] = 0.05;
  g = turn_guard(shut, 0.0, 0.8, c);
  EXPECT_EQ(g.v, 0.0);
  EXPECT_DOUBLE_EQ(g.w, 0.3);
  // Straight ahead or behind, 0.25 m from the centre, either turn strikes it (the corner of
  // the box's front or rear edge passes there 23 deg into the turn; a person stood 2 cm
  // behind Joh circling in LookForFlo, team seed 1 at 123 s): Joh moves straight away
  // first. 0.2 m at the side (0.4 m from the centre) is clear of the sweep.
  g = turn_guard(scan(0, 0.05), 0.0, 0.8, c);
  EXPECT_TRUE(g.held);
  EXPECT_DOUBLE_EQ(g.v, -0.1);
  g = turn_guard(scan(4, 0.05), 0.0, -0.8, c);
  EXPECT_TRUE(g.held);
  EXPECT_DOUBLE_EQ(g.v, 0.1);
  EXPECT_FALSE(turn_guard(scan(2, 0.2), 0.0, 0.8, c).held);
  // Driving straight is no turn.
  EXPECT_FALSE(turn_guard(scan(1, 0.05), 0.3, 0.0, c).held);
  // Off.
  c.turn_corner_m = 0;
  EXPECT_FALSE(turn_guard(scan(1, 0.05), 0.0, 0.8, c).held);
}


// A chair leg behind on the left, heard by the rear beam a scan ago and between the beams
// now (team seed 12, 156-168 s: Joh turning on the spot in GoToPile and Dodge struck the legs
// of a chair behind it four times, its rear beam reading 0.05 m now and then).
TEST(Steer, ATurnWaitsForAnEchoRememberedBehindThatTheScanNoLongerHears) {
  JohConfig c = guard_config();
  c.turn_exact = true;
  const SonarScan clear = clear_ring();
  const std::vector<Point> leg = {{-0.26, 0.08}};  // 0.27 m from the centre, 163 deg
  EXPECT_FALSE(turn_guard(clear, 0.0, 0.8, c).held);  // the scan alone: nothing near
  // Remembered: a left turn swings the rear left corner into it; Joh drives on first.
  auto g = turn_guard(clear, 0.0, 0.8, c, leg);
  EXPECT_TRUE(g.held);
  EXPECT_EQ(g.w, 0.0);
  EXPECT_DOUBLE_EQ(g.v, 0.1);
  EXPECT_FALSE(turn_guard(clear, 0.0, -0.8, c, leg).held);  // a right turn swings it away
  // Remembered farther than the corners' sweep: no matter.
  EXPECT_FALSE(turn_guard(clear, 0.0, 0.8, c, {{-0.40, 0.10}}).held);
  // With something remembered just ahead of the box too, there is no way on: the freeing turn.
  g = turn_guard(clear, 0.0, 0.8, c, {{-0.26, 0.08}, {0.28, 0.0}});
  EXPECT_EQ(g.v, 0.0);
  EXPECT_DOUBLE_EQ(g.w, -0.8);
}

// Which way is safe, by the echo's quadrant and by sweeping the box (turn_guard.exact).
TEST(Steer, OffTheRearEdgeTheSafeTurnIsTheOtherWayThanBesideTheBox) {
  JohConfig c = guard_config();
  const SonarScan clear = clear_ring();
  const std::vector<Point> behind_edge = {{-0.26, 0.08}}, beside = {{-0.12, 0.24}};  // 163 and 117 deg
  // The box turned left meets the one behind its rear edge within a few degrees, right not for 30.
  EXPECT_LT(sweep_contact_deg(behind_edge[0], 1.0, c), 20.0);
  EXPECT_GT(sweep_contact_deg(behind_edge[0], -1.0, c), 30.0);
  EXPECT_LT(sweep_contact_deg(beside[0], -1.0, c), sweep_contact_deg(beside[0], 1.0, c));
  EXPECT_EQ(sweep_contact_deg({-0.60, 0.0}, 1.0, c), 90.0);
  // The quadrant: behind on the left, a left turn is taken for safe, also off the rear edge.
  EXPECT_FALSE(turn_guard(clear, 0.0, 0.8, c, behind_edge).held);
  EXPECT_TRUE(turn_guard(clear, 0.0, -0.8, c, behind_edge).held);
  EXPECT_FALSE(turn_guard(clear, 0.0, 0.8, c, beside).held);
  // The sweep: beside the box the same; off its rear edge the other way round.
  c.turn_exact = true;
  EXPECT_TRUE(turn_guard(clear, 0.0, 0.8, c, behind_edge).held);
  EXPECT_FALSE(turn_guard(clear, 0.0, -0.8, c, behind_edge).held);
  EXPECT_FALSE(turn_guard(clear, 0.0, 0.8, c, beside).held);
  EXPECT_TRUE(turn_guard(clear, 0.0, -0.8, c, beside).held);
}

TEST(Perception, LitterPlacedWithThePoseOfItsFrame) {
  const JohConfig c = config();
  Perception per(c);
  // Joh drives along +x at 0.2 m/s; the frame at t=1 s (x=0.2) shows litter 2 m ahead,
  // and its result arrives at t=2 s, when Joh is at x=0.4.
  for (int k = 0; k <= 200; ++k) per.on_odometry(k * 10'000, {0.002 * k, 0, 0});
  per.update(2.0);
  per.on_litter(litter_at(c, 1'000'000, 2.0, 0.3), 2.0);
  per.on_litter(litter_at(c, 1'000'000, 2.0, 0.3), 2.0);  // a second sighting makes it a target
  const LitterTarget* t = per.target();
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->p.x, 2.2, 0.01);  // 0.2 + 2.0, not 0.4 + 2.0
  EXPECT_NEAR(t->p.y, 0.3, 0.01);
  EXPECT_GT(per.litter_confidence(), 0.9);
  // Weak responses do not count; nothing more seen: the confidence decays to 0.
  per.on_litter(litter_at(c, 1'500'000, 1.0, -0.5, 0.1f), 2.0);
  per.update(6.0);
  EXPECT_EQ(per.litter_confidence(), 0.0);
}

// Frames at `hz` from t0 for `secs` that do not show the target 2 m ahead; its hits after.
int hits_after_misses(JohConfig c, double miss_every_s, double hz, double secs) {
  c.litter_miss_every_s = miss_every_s;
  Perception per(c);
  per.on_odometry(0, {0, 0, 0});
  per.on_odometry(100'000'000, {0, 0, 0});
  per.update(1.0);
  for (int k = 0; k < 8; ++k) per.on_litter(litter_at(c, 1'000'000 + k * 1000, 2.0, 0.0), 1.0);
  const int n = static_cast<int>(secs * hz + 0.5);
  for (int k = 1; k <= n; ++k) {
    cleaning::litter_seen_t none{};
    none.utime = 1'007'000 + static_cast<int64_t>(k * 1e6 / hz);
    per.on_litter(none, 1.0 + k / hz);
  }
  for (const auto& t : per.targets()) return t.hits;
  return -1;
}

TEST(Perception, AMissCountsFrameTimeNotFramesWhenSet) {
  const JohConfig c = config();
  // Per frame (0): half a second of misses costs 2 hits a frame, whatever the frame rate.
  EXPECT_EQ(hits_after_misses(c, 0.0, 4.0, 0.5), 8 - 2 * 2);
  EXPECT_EQ(hits_after_misses(c, 0.0, 30.0, 0.1), 8 - 2 * 3);
  // Every 0.24 s of such frames: the same cost at 4 and at 30 frames a second.
  EXPECT_EQ(hits_after_misses(c, 0.24, 4.0, 0.5), 8 - 2 * 2);
  EXPECT_EQ(hits_after_misses(c, 0.24, 30.0, 0.5), 8 - 2 * 2);
  EXPECT_EQ(hits_after_misses(c, 0.24, 30.0, 0.2), 8);
}

TEST(Perception, ASightingBetweenMissesStartsTheMissedTimeAgain) {
  JohConfig c = config();
  c.litter_miss_every_s = 0.25;
  Perception per(c);
  per.on_odometry(0, {0, 0, 0});
  per.on_odometry(100'000'000, {0, 0, 0});
  per.update(1.0);
  int64_t t = 1'000'000;
  for (int k = 0; k < 4; ++k) per.on_litter(litter_at(c, t += 33'000, 2.0, 0.0), 1.0);
  // 0.2 s missed, seen, 0.2 s missed, seen ...: never 0.25 s in a row, never a miss counted.
  for (int round = 0; round < 5; ++round) {
    for (int k = 0; k < 6; ++k) {
      cleaning::litter_seen_t none{};
      none.utime = t += 33'000;
      per.on_litter(none, 1.0);
    }
    per.on_litter(litter_at(c, t += 33'000, 2.0, 0.0), 1.0);
  }
  ASSERT_EQ(per.targets().size(), 1u);
  EXPECT_EQ(per.targets()[0].hits, 4 + 5);
}

TEST(JohConfigLitter, ANegativeMissTimeIsNamed) {
  expect_named_error(joh_yaml_text(), "miss_every_s: 0.0", "miss_every_s: -1", "litter.miss_every_s");
}

TEST(Perception, FreeSpaceObstacleFromTheLowestNonCarpetCell) {
  const JohConfig c = config();
  Perception per(c);
  per.on_odometry(0, {0, 0, 0});
  per.update(0.0);
  cleaning::free_space_t m = all_free(c, 0);
  // Column 8 (just right of the middle) is blocked from row 6 up.
  for (int r = 0; r <= 6; ++r) m.is_free[static_cast<std::size_t>(r * m.cols + 8)] = false;
  per.on_free_space(m, 0.5);
  per.update(0.5);
  const auto obs = per.obstacles_body();
  ASSERT_EQ(obs.size(), 1u);
  const auto f = c.camera.image_to_floor({8 * 20.0 + 9.5, 7 * 20.0 - 0.5});
  ASSERT_TRUE(f);
  EXPECT_NEAR(obs[0].x, f->x(), 1e-9);
  EXPECT_NEAR(obs[0].y, f->y(), 1e-9);
  EXPECT_LT(obs[0].y, 0.0);  // right of the axis
  per.update(5.0);           // stale
  EXPECT_TRUE(per.obstacles_body().empty());
  EXPECT_FALSE(per.vision_ok());
}

TEST(LookMap, FloorAlongAHeadingIsStaleUntilSeenAgain) {
  LookMap m(0.25, 20.0);
  const Pose joh{1.0, 1.0, 0.0};
  // Nothing seen yet: the whole corridor 0.5..2.5 m ahead, 1 m wide (in whole cells) is stale.
  const double fresh = m.stale_along(joh, 0.0, 0.5, 2.5, 0.5, 10.0, 120.0);
  EXPECT_GT(fresh, 2.0);
  EXPECT_LT(fresh, 3.2);
  for (double x = 1.3; x <= 3.7; x += 0.1)
    for (double y = 0.3; y <= 1.7; y += 0.1) m.seen({x, y}, 10.0);
  EXPECT_EQ(m.last_seen({2.0, 1.0}), 10.0);
  EXPECT_EQ(m.last_seen({-3.0, 1.0}), LookMap::kNever);
  EXPECT_EQ(m.last_seen({25.0, 1.0}), LookMap::kNever);  // off the map
  EXPECT_EQ(m.stale_along(joh, 0.0, 0.5, 2.5, 0.5, 20.0, 120.0), 0.0);         // just seen
  EXPECT_NEAR(m.stale_along(joh, M_PI / 2, 0.5, 2.5, 0.5, 20.0, 120.0), fresh, 0.2);  // to the left: not
  EXPECT_NEAR(m.stale_along(joh, 0.0, 0.5, 2.5, 0.5, 200.0, 120.0), fresh, 1e-9);     // long ago: stale again
}

TEST(LookMap, ThePatrolGoesToTheFloorSeenLongestAgoThatItCanSee) {
  LookMap m(0.25, 20.0);
  const Point joh{0.0, 0.0};
  EXPECT_FALSE(m.oldest_seen(joh, 100.0, 120.0, 20.0, 600.0));  // nothing seen yet: no goal
  // Floor seen at 0 s 4 m east, at 50 s 1 m north; never seen (the inside of a desk) west.
  m.seen({4.1, 0.1}, 0.0);
  m.seen({0.1, 1.1}, 50.0);
  // At 200 s: east is 200 s old but 4 m off (200 - 80), north 150 s old and 1 m off (150 - 20).
  auto g = m.oldest_seen(joh, 200.0, 120.0, 20.0, 600.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->x, 0.125, 1e-9);
  EXPECT_NEAR(g->y, 1.125, 1e-9);
  // With 5 s per metre the older one wins though farther (200 - 20 against 150 - 5).
  g = m.oldest_seen(joh, 200.0, 120.0, 5.0, 600.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->x, 4.125, 1e-9);
  // Seen within min_age: not a goal (at 100 s both are younger than 120 s).
  EXPECT_FALSE(m.oldest_seen(joh, 100.0, 120.0, 5.0, 600.0));
  // Tried (reached or given up): not a goal for min_age either.
  m.tried({4.1, 0.1}, 0.75, 200.0);
  g = m.oldest_seen(joh, 210.0, 120.0, 5.0, 600.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->y, 1.125, 1e-9);  // north, east tried
  m.tried({0.1, 1.1}, 0.75, 210.0);
  EXPECT_FALSE(m.oldest_seen(joh, 300.0, 120.0, 5.0, 600.0));  // both tried within 120 s
  EXPECT_TRUE(m.oldest_seen(joh, 331.0, 120.0, 5.0, 600.0));   // then east again
  // Ages are capped: a cell 10 m off seen at 0 s does not beat one 1 m off seen at 300 s
  // at 1000 s with a cap of 600 (600 - 200 against 600 - 20).
  LookMap c(0.25, 20.0);
  c.seen({10.1, 0.1}, 0.0);
  c.seen({0.1, 1.1}, 300.0);
  g = c.oldest_seen(joh, 1000.0, 120.0, 20.0, 600.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->y, 1.125, 1e-9);
}

TEST(LookMap, ThePatrolKeepsItsGoalsOffWhereTheFloorEnds) {
  LookMap m(0.25, 20.0);
  const Point joh{0.0, 0.0};
  // Two patches of floor seen at 0 s: by a wall 2 m north (the floor ends 0.5 m beyond it)
  // and in the open 3 m east.
  m.seen({0.1, 2.1}, 0.0);
  m.blocked({0.1, 2.6}, 0.0);
  m.seen({3.1, 0.1}, 0.0);
  // Without clearance the nearer one by the wall is the goal; with 1 m, the open one.
  auto g = m.oldest_seen(joh, 200.0, 120.0, 20.0, 600.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->y, 2.125, 1e-9);
  g = m.oldest_seen(joh, 200.0, 120.0, 20.0, 600.0, 1.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->x, 3.125, 1e-9);
  // The end of the floor was a person: seen free there later, the patch by it is a goal again.
  m.seen({0.1, 2.6}, 10.0);
  g = m.oldest_seen(joh, 200.0, 120.0, 20.0, 600.0, 1.0);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->y, 2.125, 1e-9);
}

TEST(Perception, APileJustVacuumedIsLookedBackAtOnce) {
  const JohConfig c = config();
  Perception per(c);
  per.on_odometry(1'000'000, {0, 0, 0});
  per.update(10.0);
  ASSERT_EQ(per.pile(), nullptr);
  per.look_back_at({1.0, 0.0});
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_TRUE(per.pile()->look_back);
  EXPECT_EQ(per.look_backs, 1);
  EXPECT_TRUE(per.take_new_piles().empty());  // not Flo's pile: not published as one seen made
  per.look_back_at({1.3, 0.2});               // the same place again soon: no second look
  EXPECT_EQ(per.look_backs, 1);
  per.pile_finished(per.pile()->id, true);
  EXPECT_EQ(per.pile(), nullptr);
  EXPECT_EQ(per.piles_claimed, 0);  // Flo's piles only
  per.update(10.0 + c.look_back_every_s + 1);
  per.look_back_at({1.3, 0.2});  // later: again
  EXPECT_EQ(per.look_backs, 2);
  per.update(10.0 + c.look_back_every_s + 2 + c.look_back_expire_s);
  EXPECT_EQ(per.pile(), nullptr);  // not done in time: dropped
  EXPECT_EQ(per.piles_abandoned, 0);
}

TEST(Steering, AnEchoSeenOnceStaysAnObstacleForTheEchoMemory) {
  JohConfig c = config();
  c.echo_memory_s = 1.5;
  Blackboard bb(c);
  bb.per.on_odometry(1'000'000, {0, 0, 0});
  bb.per.update(1.0);
  bb.s.t = 1.0;
  bb.s.sonar = SonarScan{true, {0.0, M_PI / 2}, {0.3, 3.0}, 3.0, 0.2, 1'000'000};
  bb.remember_echoes();
  // A chair leg 0.5 m ahead in one scan (0.3 m from the ring), then gone from the beam.
  auto ahead = [&] { return clearance(bb.obstacles(), 0.0, c.half_width); };
  EXPECT_NEAR(ahead(), 0.5, 0.02);
  bb.s.sonar = SonarScan{true, {0.0, M_PI / 2}, {3.0, 3.0}, 3.0, 0.2, 1'100'000};
  bb.s.t = 1.1;
  bb.remember_echoes();
  // Joh has driven 0.2 m on: the leg is 0.3 m ahead still, where steering must keep off it.
  bb.per.on_odometry(1'100'000, {0.2, 0, 0});
  bb.per.update(1.1);
  EXPECT_NEAR(ahead(), 0.3, 0.02);
  // Forgotten after the memory's 1.5 s.
  bb.s.t = 2.7;
  bb.s.sonar.utime = 2'700'000;
  bb.per.on_odometry(2'700'000, {0.2, 0, 0});
  bb.per.update(2.7);
  bb.remember_echoes();
  EXPECT_GT(ahead(), 2.0);
  // Without the memory only the last scan counts.
  JohConfig off = config();
  off.echo_memory_s = 0.0;
  Blackboard once(off);
  once.s.sonar = SonarScan{true, {0.0}, {0.3}, 3.0, 0.2, 1'000'000};
  once.remember_echoes();
  once.s.sonar = SonarScan{true, {0.0}, {3.0}, 3.0, 0.2, 1'100'000};
  once.remember_echoes();
  EXPECT_GT(clearance(once.obstacles(), 0.0, off.half_width), 2.0);
}

TEST(Perception, FreeFloorInViewIsLookedAt) {
  const JohConfig c = config();
  Perception per(c);
  per.on_odometry(1'000'000, {0, 0, M_PI / 2});  // facing +y
  per.update(1.0);
  cleaning::free_space_t m = all_free(c, 1'000'000);
  // The right half of the view ends in an obstacle at row 8: floor beyond it is not seen.
  for (int col = 8; col < m.cols; ++col)
    for (int r = 0; r <= 8; ++r) m.is_free[static_cast<std::size_t>(r * m.cols + col)] = false;
  per.on_free_space(m, 1.5);
  const LookMap& look = per.look_map();
  EXPECT_EQ(look.last_seen({-0.2, 1.5}), 1.0);       // ahead, left of the axis: seen (at the frame's time)
  EXPECT_EQ(look.last_seen({0.0, -1.5}), LookMap::kNever);   // behind
  EXPECT_EQ(look.last_seen({0.0, 3.5}), LookMap::kNever);    // beyond look.range_m
  EXPECT_EQ(look.last_seen({0.5, 2.5}), LookMap::kNever);    // right of the axis, beyond the obstacle
  EXPECT_EQ(look.last_seen({-0.5, 2.5}), 1.0);               // the same range on the left: seen
}



TEST(Perception, SectionTwoPileFromFlosPoseAndReport) {
  const JohConfig c = config();
  Perception per(c);
  // Joh stands at (1, 0) facing +y in its odometry. Flo is 2 m ahead of it, facing Joh's
  // right (-pi/2 relative), turning on the spot; it reports the pile 0.25 m behind it.
  for (int k = 0; k <= 1000; ++k) per.on_odometry(k * 10'000, {1.0, 0.0, M_PI / 2});
  per.update(10.0);
  per.on_radio("dump_start", {}, 5'000'000, 5.0);
  EXPECT_TRUE(per.dump_announced());
  for (int k = 0; k < 20; ++k)
    per.on_flo(flo_seen(8'000'000 + k * 100'000, 2.0 + (k % 2 ? 0.02 : -0.02), 0.0, -M_PI / 2), 10.0);
  EXPECT_TRUE(per.flo_dumping());
  per.on_radio("pile", pile_bytes(-0.25f, 0.0f), 9'900'000, 10.0);
  per.update(10.5);
  EXPECT_EQ(per.piles_placed, 0);  // waiting for sightings after the report's time
  per.update(13.1);                // none came within place_wait_s: placed from those there are
  ASSERT_EQ(per.piles_placed, 1);
  const PileEstimate* p = per.pile();
  ASSERT_NE(p, nullptr);
  // Flo at (1, 2) in odometry facing +x... (Joh faces +y, Flo -pi/2 relative: world 0);
  // 0.25 m behind it is (0.75, 2).
  EXPECT_NEAR(p->p.x, 0.75, 1e-6);
  EXPECT_NEAR(p->p.y, 2.0, 1e-6);
  EXPECT_FALSE(per.dump_announced());
  // A report with no sighting of Flo around its time is not placed.
  per.on_radio("pile", pile_bytes(-0.25f, 0.0f), 30'000'000, 30.0);
  per.update(34.0);
  EXPECT_EQ(per.piles_placed, 1);
  EXPECT_EQ(per.piles_unplaced, 1);
}

// A pile Joh is sent to: Flo's report places it 0.22 m off; once the camera has seen the pile
// in pile.refine.hits frames, the estimate is where the camera sees it, and stays there when
// the pile is out of view (a dodge took Joh away), so that GoToPile comes back to it and the
// blind pass goes over it.
PileEstimate refined_pile(JohConfig c, int frames, int64_t frame_us = 9'100'000) {
  Perception per(c);
  // Joh at (1, 0) facing +y; Flo 2 m ahead; its report puts the pile at (0.75, 2) (as above).
  for (int k = 0; k <= 1000; ++k) per.on_odometry(k * 10'000, {1.0, 0.0, M_PI / 2});
  per.update(10.0);
  per.on_radio("dump_start", {}, 5'000'000, 5.0);
  for (int k = 0; k < 20; ++k) per.on_flo(flo_seen(8'000'000 + k * 100'000, 2.0, 0.0, -M_PI / 2), 10.0);
  per.on_radio("pile", pile_bytes(-0.25f, 0.0f), 9'900'000, 10.0);
  per.update(13.1);
  EXPECT_EQ(per.piles_placed, 1);
  // A particle 1.15 m off the estimate, seen often: not the pile. The pile, 0.22 m off (within
  // pile.refine.near_seen_m: a pile seen made): the body frame's (2.1 ahead, 0.45 left) is
  // (0.55, 2.1) in odometry.
  for (int k = 0; k < 6; ++k) per.on_litter(litter_at(c, 9'000'000 + k * 1000, 2.0, -0.9), 13.2);
  for (int k = 0; k < frames; ++k) per.on_litter(litter_at(c, frame_us + k * 1000, 2.1, 0.45), 13.2);
  per.update(13.3);
  per.update(40.0);  // long out of view: the targets are gone, the estimate is kept
  EXPECT_TRUE(per.targets().empty());
  EXPECT_NE(per.pile(), nullptr);
  return per.pile() ? *per.pile() : PileEstimate{};
}

TEST(Perception, APileSeenNearItsEstimateMovesTheEstimateToIt) {
  JohConfig c = config();
  ASSERT_EQ(c.pile_refine_hits, 0);  // off in config/joh.yaml (measured, not kept on)
  c.pile_refine_hits = 3;
  PileEstimate p = refined_pile(c, 2);  // two frames: a target, not yet the pile
  EXPECT_NEAR(p.p.x, 0.75, 1e-6);
  EXPECT_NEAR(p.p.y, 2.0, 1e-6);
  EXPECT_EQ(p.sighted, 0);
  p = refined_pile(c, 3);
  EXPECT_NEAR(p.p.x, 0.55, 0.01);
  EXPECT_NEAR(p.p.y, 2.1, 0.01);
  EXPECT_EQ(p.sighted, 3);
  EXPECT_NEAR(p.placed_p.x, 0.75, 1e-6);  // where the report put it, kept
  // Litter Joh saw there more than pile.refine.before_s before the report was there before
  // the pile: not it.
  p = refined_pile(c, 5, static_cast<int64_t>((9.9 - c.pile_refine_before_s - 0.5) * 1e6));
  EXPECT_NEAR(p.p.x, 0.75, 1e-6);
  EXPECT_EQ(p.sighted, 0);
  // Farther than pile.refine.near_seen_m from a pile seen made: litter beside it, not it.
  JohConfig tight = c;
  tight.pile_refine_seen_m = 0.2;
  p = refined_pile(tight, 5);
  EXPECT_EQ(p.sighted, 0);
  c.pile_refine_hits = 0;                 // off
  p = refined_pile(c, 5);
  EXPECT_NEAR(p.p.x, 0.75, 1e-6);
}

TEST(JohConfigPile, ANegativeRefineCountIsNamed) {
  expect_named_error(joh_yaml_text(), "hits: 0", "hits: -1", "pile.refine.hits", "refine:");
}

TEST(Perception, FlosHeadingTurnedByTheSquareMarkerIsResolvedByItsTravel) {
  const JohConfig c = config();
  Perception per(c);
  for (int k = 0; k <= 600; ++k) per.on_odometry(k * 10'000, {0, 0, 0});
  per.update(6.0);
  // Flo 2 m ahead drives to Joh's left (+y) at 0.2 m/s: heading +pi/2. The server says
  // pi/2 at first, then (the marker seen turned) 0, then pi.
  const double said[] = {M_PI / 2, M_PI / 2, M_PI / 2, M_PI / 2, 0.0, 0.0, M_PI, M_PI, -M_PI / 2};
  for (int k = 0; k < 9; ++k) per.on_flo(flo_seen(1'000'000 + k * 500'000, 2.0, 0.1 * k, said[k]), 6.0);
  ASSERT_TRUE(per.last_flo());
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - M_PI / 2), 0.0, 1e-9);
  EXPECT_NEAR(per.last_flo()->odom.y, 0.8, 1e-9);
  // Turning on the spot (no travel) it follows the last heading through the turns.
  per.on_flo(flo_seen(5'500'000, 2.0, 0.8, 0.3), 6.0);
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - (M_PI / 2 + 0.3)), 0.0, 1e-9);
  per.on_flo(flo_seen(5'800'000, 2.0, 0.8, 0.6 - M_PI / 2), 6.0);
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - (M_PI / 2 + 0.6)), 0.0, 1e-9);
}

TEST(Perception, FlosHeadingIsCarriedOnAtItsTurnRateBetweenSparseSightings) {
  const JohConfig c = config();
  Perception per(c);
  for (int k = 0; k <= 800; ++k) per.on_odometry(k * 10'000, {0, 0, 0});
  per.update(8.0);
  // Flo 2 m ahead drives to Joh's left (+y) at 0.2 m/s: heading +pi/2, from its travel.
  for (int k = 0; k < 9; ++k) per.on_flo(flo_seen(1'000'000 + k * 500'000, 2.0, 0.1 * k, M_PI / 2), 8.0);
  // Then it turns on the spot at 0.9 rad/s (its dump); Joh sees it at 5.3 and 5.6 s, then
  // not until 6.6 s, when the server gives the marker's heading turned by -90 degrees.
  per.on_flo(flo_seen(5'300'000, 2.0, 0.8, M_PI / 2 + 0.27), 8.0);
  per.on_flo(flo_seen(5'600'000, 2.0, 0.8, M_PI / 2 + 0.54), 8.0);
  per.on_flo(flo_seen(6'600'000, 2.0, 0.8, 1.44), 8.0);
  // Nearest to the last heading (pi/2 + 0.54) would be the marker's 1.44; at the turn's
  // rate it is pi/2 + 1.44.
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - (M_PI / 2 + 1.44)), 0.0, 1e-9);
}

TEST(Perception, AHeadingReadFromTheMarkersPatternIsTakenAsItComes) {
  const JohConfig c = config();
  Perception per(c);
  for (int k = 0; k <= 800; ++k) per.on_odometry(k * 10'000, {0, 0, 0});
  per.update(8.0);
  // Flo 2 m ahead, standing, its heading (unchecked) 0.3; then the server reads the pattern
  // and turns its track round: 0.3 + pi, checked. Unchecked, Joh keeps it nearest 0.3.
  per.on_flo(flo_seen(1'000'000, 2.0, 0.0, 0.3), 8.0);
  cleaning::flo_pose_t turned = flo_seen(1'100'000, 2.0, 0.0, 0.3 - M_PI);
  per.on_flo(turned, 8.0);
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - 0.3), 0.0, 1e-9);
  turned = flo_seen(1'200'000, 2.0, 0.0, 0.3 - M_PI);
  turned.heading_checked = true;
  per.on_flo(turned, 8.0);
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - (0.3 - M_PI)), 0.0, 1e-9);
  // And the unchecked sightings after it follow the checked one.
  per.on_flo(flo_seen(1'300'000, 2.0, 0.0, 0.3), 8.0);
  EXPECT_NEAR(wrap(per.last_flo()->odom.theta - (0.3 - M_PI)), 0.0, 1e-9);
}

// The network's rules on scripted inputs: which CM Joh's network selects.
class JohNetwork : public ::testing::Test {
 protected:
  JohNetwork() : JohNetwork(config()) {}
  explicit JohNetwork(JohConfig c) : cfg_(std::move(c)), brain_(cfg_, source("config/networks/joh.yaml")) {}
  // Steps n ticks standing still (motors ready); returns the active CM.
  std::string run(int n, bool bump = false) {
    for (int k = 0; k < n; ++k) {
      s_.t += 0.01;
      s_.utime = static_cast<int64_t>(std::llround(s_.t * 1e6));
      s_.bump = bump;
      cmd_ = brain_.step(s_);
    }
    return brain_.active();
  }
  void vision(int64_t frame_utime) {
    cleaning::free_space_t m = all_free(cfg_, frame_utime);
    brain_.perception().on_free_space(m, s_.t);
  }
  // Free floor in view, then litter 2 m ahead and 0.5 m left seen twice; the active CM 0.3 s later.
  std::string vacuum_on_litter_ahead_left() {
    vision(s_.utime);
    run(20);
    auto& per = brain_.perception();
    per.on_litter(litter_at(cfg_, s_.utime, 2.0, 0.5), s_.t);
    per.on_litter(litter_at(cfg_, s_.utime, 2.0, 0.5), s_.t);
    return run(30);
  }
  // 7 s of SearchPile with nothing in view (vision every 0.1 s): its fastest forward speed
  // (a blind pass drives on).
  double search_fastest() {
    double v = 0.0;
    for (int k = 0; k < 70; ++k) {
      if (k % 10 == 0) vision(s_.utime);
      if (run(10) == "SearchPile") v = std::max(v, cmd_.v);
    }
    return v;
  }
  // Standing `seconds`, vision every second; the active CM then.
  std::string stand(double seconds) {
    std::string a;
    for (int k = 0; k < static_cast<int>(seconds); ++k) {
      vision(s_.utime);
      a = run(100);
    }
    return a;
  }
  // Four sonar beams, all at max range but the one behind, at `behind` m (a scan: the next
  // one is compared with it).
  void sonar_behind(double behind) {
    s_.sonar.valid = true;
    s_.sonar.angle = {0.0, M_PI / 2, M_PI, -M_PI / 2};
    s_.sonar.range = {3.0, 3.0, static_cast<float>(behind), 3.0};
    s_.sonar.max_range = 3.0;
    s_.sonar.utime = 1;
  }
  // Eight beams round the ring (ahead, then counter-clockwise), all at max range but `beam`,
  // at `range` m from the ring (none: max range for all).
  void ring_echo(int beam = -1, double range = 3.0) {
    s_.sonar.valid = true;
    s_.sonar.angle = {0, M_PI / 4, M_PI / 2, 3 * M_PI / 4, M_PI, 5 * M_PI / 4, 3 * M_PI / 2, 7 * M_PI / 4};
    s_.sonar.range.assign(8, 3.0);
    if (beam >= 0) s_.sonar.range[static_cast<std::size_t>(beam)] = range;
    s_.sonar.max_range = 3.0;
  }
  // The echo behind at `range` m in a new scan, then n ticks.
  void echo_behind(double range, int n) {
    s_.sonar.range[2] = static_cast<float>(range);
    s_.sonar.utime = s_.utime + 1;
    run(n);
  }
  JohConfig cfg_;
  Brain brain_;
  Sensors s_;
  Command cmd_;
};

TEST_F(JohNetwork, WandersOnFreeSpaceSonarWithoutVisionBumpReflexFirst) {
  EXPECT_EQ(run(50), "SonarWander");  // no vision yet
  vision(s_.utime);
  EXPECT_EQ(run(50), "Wander");
  EXPECT_GT(cmd_.v, 0.0);
  EXPECT_GT(cmd_.tool, 1.0);          // vacuum on while wandering
  EXPECT_EQ(run(5, true), "BumpReflex");
  EXPECT_EQ(run(20), "BumpReflex");   // held while it backs off
  EXPECT_LT(cmd_.v, 0.0);
  EXPECT_EQ(brain_.blackboard().bumps, 1);
  vision(s_.utime);
  EXPECT_EQ(run(250), "Wander");      // the reflex is over (hold_s)
  // Vision stops: after vision.stale_s the visual FDs lose confidence.
  EXPECT_EQ(run(350), "SonarWander");
}

TEST_F(JohNetwork, BumpReflexStillPressedTriesTheOtherWay) {
  vision(s_.utime);
  run(20);
  EXPECT_EQ(run(50, true), "BumpReflex");  // 0.5 s: backing off straight
  EXPECT_LT(cmd_.v, 0.0);
  EXPECT_EQ(cmd_.w, 0.0);
  run(100, true);                          // 1.5 s: turning away on the spot
  EXPECT_EQ(cmd_.v, 0.0);
  EXPECT_GT(cmd_.w, 0.0);
  run(100, true);                          // 2.5 s, still pressed: backing off in an arc, the other way
  EXPECT_EQ(brain_.active(), "BumpReflex");
  EXPECT_LT(cmd_.v, 0.0);
  EXPECT_LT(cmd_.w, 0.0);
  run(100, true);                          // 3.5 s: turning the other way
  EXPECT_EQ(cmd_.v, 0.0);
  EXPECT_LT(cmd_.w, 0.0);
  EXPECT_EQ(brain_.blackboard().bumps, 1);
}

// turn_guard.reverse_clear_m: no backing into what stands behind Joh.
class JohNetworkReverseGuard : public JohNetwork {
 protected:
  JohNetworkReverseGuard() : JohNetwork(config_with([](JohConfig& c) { c.reverse_clear_m = 0.30; })) {}
};

TEST_F(JohNetworkReverseGuard, TheBumpReflexDoesNotBackIntoSomeoneStandingBehind) {
  vision(s_.utime);
  // Someone 5 cm behind the sonar ring (0.25 m from the centre, 5 cm from the box's back).
  sonar_behind(0.05);
  run(20);
  EXPECT_EQ(run(50, true), "BumpReflex");  // 0.5 s: it would back off straight
  EXPECT_EQ(cmd_.v, 0.0);
  EXPECT_EQ(cmd_.w, 0.0);
  const int64_t held = brain_.blackboard().reverses_held;
  EXPECT_GT(held, 0);
  // They step away (the echo behind at 1.2 m): the reflex backs off as before.
  echo_behind(1.2, 1);
  run(5, true);
  EXPECT_EQ(brain_.active(), "BumpReflex");
  EXPECT_LT(cmd_.v, 0.0);
  EXPECT_EQ(brain_.blackboard().reverses_held, held);
}

TEST_F(JohNetworkReverseGuard, AnEchoBehindButBesideTheBoxsWidthDoesNotHoldTheReverse) {
  vision(s_.utime);
  ring_echo(3, 0.6);  // 0.6 m out at 135 deg: 0.57 m to the side of the axis, beyond the box's half width
  run(20);
  EXPECT_EQ(run(50, true), "BumpReflex");
  EXPECT_LT(cmd_.v, 0.0);
  EXPECT_EQ(brain_.blackboard().reverses_held, 0);
}

// bump.guard_behind: the reflex's turn swings the box's back corners into whoever stands
// behind Joh; with an echo behind within their reach, its turns are guarded.
class JohNetworkBumpGuardBehind : public JohNetwork {
 protected:
  JohNetworkBumpGuardBehind() : JohNetwork(config_with([](JohConfig& c) { c.bump_guard_behind = true; })) {}
};

TEST_F(JohNetworkBumpGuardBehind, TheReflexsTurnIsGuardedWithSomeoneStandingBehind) {
  vision(s_.utime);
  ring_echo(5, 0.05);  // behind on the right (225 deg), 5 cm from the ring: the back right corner's way
  run(20);
  EXPECT_TRUE(brain_.blackboard().echo_behind_corners());
  const int64_t before = brain_.blackboard().turns_held;
  EXPECT_EQ(run(150, true), "BumpReflex");  // 1.5 s: in its turn
  EXPECT_GT(brain_.blackboard().turns_held, before);
  EXPECT_EQ(cmd_.w, 0.0);
}

TEST_F(JohNetworkBumpGuardBehind, AnEchoBesideOrFartherBehindLeavesTheReflexsTurnAlone) {
  vision(s_.utime);
  ring_echo(2, 0.05);  // beside the axle (90 deg): not behind
  run(20);
  EXPECT_FALSE(brain_.blackboard().echo_behind_corners());
  ring_echo(4, 0.30);  // behind, 0.5 m from the centre: beyond the corners' reach
  run(20);
  EXPECT_FALSE(brain_.blackboard().echo_behind_corners());
  const int64_t before = brain_.blackboard().turns_held;
  EXPECT_EQ(run(150, true), "BumpReflex");
  EXPECT_EQ(cmd_.v, 0.0);
  EXPECT_NE(cmd_.w, 0.0);
  EXPECT_EQ(brain_.blackboard().turns_held, before);
}

TEST_F(JohNetwork, TheTurnGuardHoldsWandersTurnsButNotTheBumpReflexs) {
  // A leg 5 cm from the sonar ring beside the axle, on the left: a turn either way would
  // swing a corner of the box into it (turn_guard).
  vision(s_.utime);
  ring_echo(2, 0.05);
  EXPECT_EQ(run(100), "Wander");
  const int64_t held_wandering = brain_.blackboard().turns_held;
  EXPECT_GT(held_wandering, 0);  // Wander would turn: held
  // The bump reflex turns as it must (a contact already made): 1.5 s in, on the spot.
  EXPECT_EQ(run(150, true), "BumpReflex");
  EXPECT_EQ(cmd_.v, 0.0);
  EXPECT_NE(cmd_.w, 0.0);
  EXPECT_EQ(brain_.blackboard().turns_held, held_wandering);
}

class JohNetworkPersonGuard : public JohNetwork {
 protected:
  JohNetworkPersonGuard() : JohNetwork(config_with([](JohConfig& c) { c.turn_person_s = 8.0; })) {}
};

TEST_F(JohNetworkPersonGuard, TheBumpReflexsTurnIsGuardedJustAfterSomeoneWalkedUp) {
  vision(s_.utime);
  ring_echo();
  EXPECT_EQ(run(20), "Wander");
  // Someone walks at Joh's left side at 0.6 m/s and stops 5 cm from the sonar ring, beside
  // the axle: a turn either way would swing a corner of the box into them.
  for (double r = 0.9; r > 0.05; r -= 0.06) {
    s_.sonar.range[2] = r;
    s_.sonar.utime = s_.utime + 1;
    run(10);
  }
  s_.sonar.range[2] = 0.05;
  EXPECT_GE(brain_.blackboard().dodges, 1);
  EXPECT_TRUE(brain_.blackboard().person_lately());
  // A bump now: the reflex backs off, then would turn on the spot; beside someone who has just
  // walked up, the turn waits (moving straight away instead).
  const int64_t before = brain_.blackboard().turns_held;
  EXPECT_EQ(run(150, true), "BumpReflex");
  EXPECT_GT(brain_.blackboard().turns_held, before);
  EXPECT_EQ(cmd_.w, 0.0);
  // turn_guard.person_s later, the same echo (standing still since) is furniture to the
  // reflex again: its turn is not held.
  run(800);
  EXPECT_FALSE(brain_.blackboard().person_lately());
  const int64_t later = brain_.blackboard().turns_held;
  EXPECT_EQ(run(150, true), "BumpReflex");
  EXPECT_NE(cmd_.w, 0.0);
  EXPECT_EQ(brain_.blackboard().turns_held, later);
}

TEST_F(JohNetwork, DodgesSomeoneWalkingAtItFromBehind) {
  vision(s_.utime);
  sonar_behind(1.2);
  EXPECT_EQ(run(20), "Wander");
  // An echo behind closes from 0.9 m at 0.6 m/s (Joh standing still): someone walking at it.
  for (int k = 0; k < 4; ++k) echo_behind(0.9 - 0.06 * k, 10);
  EXPECT_EQ(run(10), "Dodge");
  EXPECT_GT(cmd_.v, 0.0);             // away from it: forwards
  EXPECT_GE(brain_.blackboard().dodges, 1);
  // A still echo at the same range is no reason to dodge: after hold_s, back to Wander.
  vision(s_.utime);
  EXPECT_EQ(run(250), "Wander");
}

// dodge.scans: the echo must close in that many scans running before Joh dodges.
JohConfig dodge_scans(int n) {
  JohConfig c = config();
  c.approach_scans = n;
  return c;
}
class JohNetworkDodgeScans : public JohNetwork, public ::testing::WithParamInterface<int> {
 protected:
  JohNetworkDodgeScans() : JohNetwork(dodge_scans(GetParam())) {}
};

TEST_P(JohNetworkDodgeScans, DodgesOnceTheEchoHasClosedInThatManyScans) {
  vision(s_.utime);
  sonar_behind(1.2);
  EXPECT_EQ(run(20), "Wander");
  for (int k = 0; k < GetParam(); ++k) {
    EXPECT_EQ(brain_.active(), "Wander") << "after " << k << " closing scans";
    echo_behind(0.9 - 0.06 * k, 10);
  }
  EXPECT_EQ(run(1), "Dodge");
}
INSTANTIATE_TEST_SUITE_P(Scans, JohNetworkDodgeScans, ::testing::Values(1, 2, 3));

// dodge.near_m: an echo closing nearer than that needs only dodge.near_scans scans.
JohConfig dodge_near() {
  JohConfig c = config();
  c.approach_scans = 3;
  c.approach_near_m = 0.6;
  c.approach_near_scans = 2;
  return c;
}
class JohNetworkDodgeNear : public JohNetwork, public ::testing::WithParamInterface<double> {
 protected:
  JohNetworkDodgeNear() : JohNetwork(dodge_near()) {}
};

TEST_P(JohNetworkDodgeNear, ANearEchoNeedsFewerScans) {
  const double start = GetParam();
  vision(s_.utime);
  sonar_behind(start + 0.1);
  run(20);
  for (int k = 0; k < 2; ++k) echo_behind(start - 0.06 * k, 10);
  // Two closing scans: a dodge for the echo that came within near_m, not for the far one.
  EXPECT_EQ(run(1), start < 0.6 ? "Dodge" : "Wander") << "from " << start << " m";
}
INSTANTIATE_TEST_SUITE_P(Start, JohNetworkDodgeNear, ::testing::Values(0.85, 0.55));

TEST(JohConfigTurnGuard, ANegativeReverseClearanceIsNamed) {
  expect_named_error(joh_yaml_text(), "reverse_clear_m: 0.", "reverse_clear_m: -0.3", "turn_guard.reverse_clear_m",
                     "turn_guard:");
}

TEST(JohConfigDodge, NoScansIsNamed) {
  expect_named_error(joh_yaml_text(), "scans: 2", "scans: 0", "dodge.scans", "dodge:");
}

TEST_F(JohNetwork, WanderHeadsForFloorNotSeenLately) {
  // Joh looks to its left (+y), then straight ahead (+x): the floor to its right is the
  // floor not yet seen, and Wander turns to it.
  s_.odo = {0, 0, M_PI / 2};
  run(20);
  vision(s_.utime);
  run(10);
  s_.odo = {0, 0, 0};
  run(10);
  vision(s_.utime);
  EXPECT_EQ(run(100), "Wander");      // past look.replan_s: the heading chosen afresh
  EXPECT_LT(cmd_.w, -0.3);
  EXPECT_GT(cmd_.tool, 1.0);
  // Without the look map it keeps (nearly) straight on.
  JohConfig off = cfg_;
  off.look_on = false;
  Brain plain(off, source("config/networks/joh.yaml"));
  Sensors s;
  Command cmd;
  for (int k = 0; k < 60; ++k) {
    s.t += 0.01;
    s.utime = static_cast<int64_t>(std::llround(s.t * 1e6));
    s.odo = {0, 0, k < 30 ? M_PI / 2 : 0.0};
    if (k == 20 || k == 40) {
      cleaning::free_space_t m = all_free(off, s.utime - 10'000);
      plain.perception().on_free_space(m, s.t);
    }
    cmd = plain.step(s);
  }
  EXPECT_EQ(plain.active(), "Wander");
  EXPECT_GT(cmd.w, -0.1);
}

TEST_F(JohNetwork, ShortLookForFloThatWasNotSeenLately) {
  vision(s_.utime);
  run(20);
  auto& per = brain_.perception();
  per.on_radio("dump_start", {}, s_.utime, s_.t);
  EXPECT_EQ(run(30), "LookForFlo");
  EXPECT_EQ(cmd_.tool, 0.0);
  vision(s_.utime);
  EXPECT_EQ(run(200), "LookForFlo");  // 2.3 s: still looking (flo.look_far_s)
  vision(s_.utime);
  EXPECT_EQ(run(200), "Wander");      // 4.3 s: given up, Flo is far off
  EXPECT_TRUE(per.dump_announced());
  EXPECT_FALSE(per.flo_dumping());
}

// A dump announced while Joh servos on litter and Flo was not seen lately (far off, beyond
// the marker finder's reach): with flo.look_spares_litter the look ends at once and Joh
// vacuums on; without it, the look's circle turns the litter out of view.
class JohNetworkDumpWhileVacuuming : public JohNetwork {
 protected:
  explicit JohNetworkDumpWhileVacuuming(bool spare)
      : JohNetwork(config_with([spare](JohConfig& c) { c.flo_look_spares_litter = spare; })) {}
  // Vacuuming on litter ahead-left, then a dump announced; the active CM 0.3 s later.
  std::string dump_announced_while_vacuuming() {
    EXPECT_EQ(vacuum_on_litter_ahead_left(), "Vacuum");
    brain_.perception().on_radio("dump_start", {}, s_.utime, s_.t);
    return run(30);
  }
};

class JohNetworkLookSparesLitter : public JohNetworkDumpWhileVacuuming {
 protected:
  JohNetworkLookSparesLitter() : JohNetworkDumpWhileVacuuming(true) {}
};

class JohNetworkLookTakesLitter : public JohNetworkDumpWhileVacuuming {
 protected:
  JohNetworkLookTakesLitter() : JohNetworkDumpWhileVacuuming(false) {}
};

TEST_F(JohNetworkLookSparesLitter, AFarLookIsNotMadeWhileLitterIsInView) {
  EXPECT_EQ(dump_announced_while_vacuuming(), "Vacuum");
  EXPECT_GT(cmd_.w, 0.0);  // still servoing on the litter to the left
  EXPECT_GT(cmd_.tool, 1.0);
  EXPECT_TRUE(brain_.perception().dump_announced());
  EXPECT_FALSE(brain_.perception().flo_dumping());
}

TEST_F(JohNetworkLookSparesLitter, FloSeenLatelyIsLookedForAsBefore) {
  vision(s_.utime);
  run(20);
  auto& per = brain_.perception();
  per.on_flo(flo_seen(s_.utime, 2.0, -0.8, 0.0), s_.t);  // one sighting: not in view
  for (int k = 0; k < 3; ++k) stand(1.0);                 // 3 s: within flo.known_s
  ASSERT_TRUE(per.last_flo().has_value());
  EXPECT_EQ(dump_announced_while_vacuuming(), "LookForFlo");
}

TEST_F(JohNetworkLookTakesLitter, WithoutTheRuleTheLookLeavesTheLitter) {
  EXPECT_EQ(dump_announced_while_vacuuming(), "LookForFlo");
  EXPECT_EQ(cmd_.tool, 0.0);
  EXPECT_TRUE(brain_.perception().flo_dumping());
}

TEST_F(JohNetwork, VacuumServoesOnLitterThenTrackFloDuringADump) {
  EXPECT_EQ(vacuum_on_litter_ahead_left(), "Vacuum");
  auto& per = brain_.perception();
  EXPECT_GT(cmd_.w, 0.0);             // the litter is to the left
  EXPECT_GT(cmd_.tool, 1.0);
  // Flo announces a dump and is in view: watching Flo comes first.
  per.on_radio("dump_start", {}, s_.utime, s_.t);
  per.on_flo(flo_seen(s_.utime - 100'000, 2.0, -0.8, 0.0), s_.t);
  per.on_flo(flo_seen(s_.utime, 2.0, -0.8, 0.0), s_.t);  // two sightings: Flo in view
  EXPECT_EQ(run(30), "TrackFlo");
  EXPECT_LT(cmd_.w, 0.0);             // Flo is to the right
  // The report: the pile is placed, then Joh goes there (the litter target aged out).
  const int64_t report = s_.utime;
  per.on_radio("pile", pile_bytes(-0.3f, 0.0f), report, s_.t);
  vision(s_.utime);
  run(60);
  EXPECT_EQ(per.piles_placed, 0);
  per.on_flo(flo_seen(report + 500'000, 2.0, -0.8, 0.0), s_.t);  // a sighting after the report
  run(10);
  EXPECT_EQ(per.piles_placed, 1);
  vision(s_.utime);
  EXPECT_EQ(run(450), "GoToPile");
}

// vacuum.straight_m (robots/joh/behaviours.cpp drive_straight_over), on and off.
class JohNetworkStraightOver : public JohNetwork, public ::testing::WithParamInterface<double> {
 protected:
  JohNetworkStraightOver() : JohNetwork(config_with([](JohConfig& c) { c.vacuum_straight_m = GetParam(); })) {}
  // Litter seen 2 m ahead and `left` m left, Vacuum servoing on it; then Joh (standing in for
  // its travel) set at (x, y) facing along its path: the active CM a tick later.
  std::string vacuuming_at(double x, double y = -0.01, double left = 0.01) {
    vision(s_.utime);
    run(20);
    auto& per = brain_.perception();
    per.on_litter(litter_at(cfg_, s_.utime, 2.0, left), s_.t);
    per.on_litter(litter_at(cfg_, s_.utime, 2.0, left), s_.t);
    EXPECT_EQ(run(30), "Vacuum");
    s_.odo = {x, y, 0.0};
    return run(1);
  }
};

TEST_P(JohNetworkStraightOver, LitterAboutToPassUnderTheNozzleIsDrivenStraightOver) {
  EXPECT_EQ(vacuuming_at(1.85), "Vacuum");  // 15 cm ahead, 2 cm left
  if (GetParam() > 0.0) {
    EXPECT_EQ(cmd_.w, 0.0);
    EXPECT_NEAR(cmd_.v, cfg_.vacuum_speed, 1e-9);
  } else {
    EXPECT_GT(cmd_.w, 0.0);  // the servo steers on its 8 deg bearing
  }
}

TEST_P(JohNetworkStraightOver, LitterUnderTheCentreIsDrivenOverNotTurnedOnTheSpot) {
  // 1 cm behind the centre, 2 cm left: its bearing is 117 deg.
  EXPECT_EQ(vacuuming_at(2.01), "Vacuum");
  if (GetParam() > 0.0) {
    EXPECT_EQ(cmd_.w, 0.0);
    EXPECT_GT(cmd_.v, 0.0);
    s_.odo = {2.0 + cfg_.vacuum_pass_m + 0.02, -0.01, 0.0};  // driven on: past it, done
    run(1);
    EXPECT_EQ(brain_.perception().target(), nullptr);
    EXPECT_NE(run(20), "Vacuum");
  } else {
    EXPECT_EQ(cmd_.v, 0.0);  // turning on the spot on top of it (team seed 7, 417 s)
    EXPECT_GT(std::abs(cmd_.w), 0.1);
  }
}

TEST_P(JohNetworkStraightOver, LitterBesideTheNozzleIsStillSteeredOn) {
  EXPECT_EQ(vacuuming_at(1.9, 0.0, 0.2), "Vacuum");  // 10 cm ahead, 20 cm left: beyond the straight lane
  EXPECT_GT(cmd_.w, 0.1);
}

INSTANTIATE_TEST_SUITE_P(OnAndOff, JohNetworkStraightOver, ::testing::Values(0.3, 0.0));

TEST(JohConfigVacuum, ANegativeStraightDistanceIsNamed) {
  expect_named_error(joh_yaml_text(), "pass_m: 0.12", "pass_m: 0.12\n  straight_m: -0.1", "vacuum.straight_m", "vacuum:");
}

TEST_F(JohNetwork, ALookBackIsLookedAtFromWhereTheCameraFindsAPile) {
  vision(s_.utime);
  run(20);
  auto& per = brain_.perception();
  per.look_back_at({0.5, 0.0});  // just driven over, ahead of Joh
  EXPECT_EQ(run(10), "GoToPile");
  EXPECT_LT(cmd_.v, 0.0);        // inside the blind zone: backing off
  // Out of the blind zone at 1.0 m, where the view's edge still cuts the pile: on backing off.
  s_.odo = {-0.5, 0.0, 0.0};
  vision(s_.utime);
  EXPECT_EQ(run(10), "GoToPile");
  EXPECT_LT(cmd_.v, 0.0);
  s_.odo = {-0.5 - (cfg_.look_back_view_m - 1.0) - 0.01, 0.0, 0.0};
  vision(s_.utime);
  EXPECT_EQ(run(10), "SearchPile");
  // Looked at (turn, sweep) and nothing seen: done, with no blind pass over it again.
  EXPECT_LE(search_fastest(), 0.0);
  EXPECT_EQ(per.pile(), nullptr);
  EXPECT_EQ(brain_.active(), "Wander");
}

// With the pile places on (off in config/joh.yaml: measured, not kept on).
JohConfig with_places() {
  JohConfig c = config();
  c.places.on = true;
  return c;
}
class JohNetworkPlaces : public JohNetwork {
 protected:
  JohNetworkPlaces() : JohNetwork(with_places()) {}
};

TEST_F(JohNetworkPlaces, APlaceWhereAPileWasTakenIsVisitedAgainWhenDueWithNoBlindPass) {
  vision(s_.utime);
  run(20);
  auto& per = brain_.perception();
  per.pile_taken({3.0, 0.0});  // a pile vacuumed 3 m ahead
  EXPECT_EQ(stand(cfg_.places.revisit_s - 2), "Wander");
  EXPECT_EQ(stand(3), "GoToPile");  // due: to a viewpoint short of it
  EXPECT_GT(cmd_.v, 0.0);
  s_.odo = {3.0 - cfg_.pile_view_m + 0.05, 0.0, 0.0};
  vision(s_.utime);
  EXPECT_EQ(run(10), "SearchPile");
  EXPECT_LE(search_fastest(), 0.0);  // looked at, nothing there: done, no blind pass
  EXPECT_EQ(per.pile(), nullptr);
  EXPECT_EQ(brain_.active(), "Wander");
  ASSERT_EQ(per.pile_places().places().size(), 1u);
  EXPECT_EQ(per.pile_places().places()[0].misses, 1);
}

// pile.done_near_m (on and off): a pile Flo reported, the camera has not placed it, and Joh
// vacuums litter 0.45 m from its estimate.
class JohNetworkDoneNear : public JohNetwork, public ::testing::WithParamInterface<double> {
 protected:
  JohNetworkDoneNear() : JohNetwork(config_with([](JohConfig& c) { c.pile_done_near_m = GetParam(); })) {}
  // Flo 2 m ahead, 0.8 m right, seen as it reports the pile 0.3 m behind it: at (1.7, -0.8).
  void place_pile_ahead_right() {
    vision(s_.utime);
    run(20);
    auto& per = brain_.perception();
    per.on_radio("dump_start", {}, s_.utime, s_.t);
    per.on_flo(flo_seen(s_.utime - 100'000, 2.0, -0.8, 0.0), s_.t);
    per.on_flo(flo_seen(s_.utime, 2.0, -0.8, 0.0), s_.t);
    run(30);
    const int64_t report = s_.utime;
    per.on_radio("pile", pile_bytes(-0.3f, 0.0f), report, s_.t);
    vision(s_.utime);
    run(60);
    per.on_flo(flo_seen(report + 500'000, 2.0, -0.8, 0.0), s_.t);  // a sighting after the report
    run(10);
  }
};

TEST_P(JohNetworkDoneNear, LitterBesideAnEstimateNotPlacedByTheCameraSendsJohToLookAgain) {
  place_pile_ahead_right();
  auto& per = brain_.perception();
  ASSERT_EQ(per.piles_placed, 1);
  ASSERT_NE(per.pile(), nullptr);
  const int id = per.pile()->id;
  EXPECT_NEAR(per.pile()->p.x, 1.7, 0.02);
  EXPECT_NEAR(per.pile()->p.y, -0.8, 0.02);
  // Litter 0.45 m left of it, servoed on and driven over.
  vision(s_.utime);
  per.on_litter(litter_at(cfg_, s_.utime, 1.7, -0.35), s_.t);
  per.on_litter(litter_at(cfg_, s_.utime, 1.7, -0.35), s_.t);
  ASSERT_EQ(run(30), "Vacuum");
  s_.odo = {1.7 + cfg_.vacuum_pass_m + 0.02, -0.35, 0.0};
  run(1);
  EXPECT_EQ(per.targets().size(), 0u);
  if (GetParam() > 0) {
    ASSERT_NE(per.pile(), nullptr);  // not done: to be looked at again, with no blind pass
    EXPECT_EQ(per.pile()->id, id);
    EXPECT_TRUE(per.pile()->look_back);
    EXPECT_EQ(per.pile_rechecks, 1);
    vision(s_.utime);
    EXPECT_EQ(run(30), "GoToPile");
    EXPECT_LT(cmd_.w, 0.0);  // inside the blind zone, behind on the right: turning to face it, to back off
  } else {
    EXPECT_EQ(per.pile(), nullptr);  // taken for the pile
    EXPECT_EQ(per.piles_claimed, 1);
  }
}

TEST_P(JohNetworkDoneNear, LitterOnTheEstimateFinishesThePile) {
  place_pile_ahead_right();
  auto& per = brain_.perception();
  ASSERT_EQ(per.piles_placed, 1);
  vision(s_.utime);
  per.on_litter(litter_at(cfg_, s_.utime, 1.75, -0.75), s_.t);  // 7 cm off the estimate
  per.on_litter(litter_at(cfg_, s_.utime, 1.75, -0.75), s_.t);
  ASSERT_EQ(run(30), "Vacuum");
  s_.odo = {1.75 + cfg_.vacuum_pass_m + 0.02, -0.75, 0.0};
  run(1);
  EXPECT_EQ(per.pile(), nullptr);
  EXPECT_EQ(per.piles_claimed, 1);
  EXPECT_EQ(per.pile_rechecks, 0);
}

// A dodge beside a pile moves Joh on: when Vacuum takes over again, its target lies behind and
// beside. That is no "driven over" (team seed 7, 219 s: a pile of 49 seen made, 0.2 m off when a
// person came, was taken for done and vacuumed only 257 s later, by chance).
TEST_P(JohNetworkDoneNear, ATargetBesideJohAfterADodgeIsNoPileDone) {
  place_pile_ahead_right();
  auto& per = brain_.perception();
  vision(s_.utime);
  per.on_litter(litter_at(cfg_, s_.utime, 1.75, -0.75), s_.t);
  per.on_litter(litter_at(cfg_, s_.utime, 1.75, -0.75), s_.t);
  ASSERT_EQ(run(30), "Vacuum");
  sonar_behind(1.2);
  run(10);
  for (int k = 0; k < 4; ++k) echo_behind(0.9 - 0.06 * k, 10);
  ASSERT_EQ(brain_.active(), "Dodge");
  s_.odo = {1.95, -0.35, 0.0};  // the dodge took Joh past the pile, 0.4 m to its left
  std::string a;
  for (int k = 0; k < 400 && a != "Vacuum"; ++k) a = run(1);
  ASSERT_EQ(a, "Vacuum");
  run(5);
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_EQ(per.piles_claimed, 0);
  EXPECT_EQ(brain_.active(), "Vacuum");
  EXPECT_NE(cmd_.w, 0.0);  // turning back to it
}

INSTANTIATE_TEST_SUITE_P(OnAndOff, JohNetworkDoneNear, ::testing::Values(0.25, 0.0));

TEST(JohConfigPile, ANegativeDoneNearIsNamed) {
  expect_named_error(joh_yaml_text(), "done_m: 0.5", "done_m: 0.5\n  done_near_m: -1", "pile.done_near_m", "pile:");
}

// pile.search_own_time (on and off): SearchPile's look at a place, cut into by a servo on
// other litter for 6 s.
class JohNetworkSearchTime : public JohNetwork, public ::testing::WithParamInterface<bool> {
 protected:
  JohNetworkSearchTime() : JohNetwork(config_with([](JohConfig& c) {
    c.places.on = true;
    c.search_own_time = GetParam();
  })) {}
};

TEST_P(JohNetworkSearchTime, ALookCutIntoKeepsItsOwnTimeWhenSet) {
  vision(s_.utime);
  run(20);
  auto& per = brain_.perception();
  per.pile_taken({3.0, 0.0});
  stand(cfg_.places.revisit_s + 1);
  s_.odo = {3.0 - cfg_.pile_view_m + 0.05, 0.0, 0.0};  // at the viewpoint
  vision(s_.utime);
  ASSERT_EQ(run(100), "SearchPile");                  // 1 s of the look
  for (int k = 0; k < 12; ++k) {                      // 6 s: litter to the right, seen again and again
    vision(s_.utime);
    per.on_litter(litter_at(cfg_, s_.utime, 2.0, -0.8), s_.t);
    per.on_litter(litter_at(cfg_, s_.utime, 2.0, -0.8), s_.t);
    EXPECT_EQ(run(50), "Vacuum");
  }
  // The litter is gone from view; back to the place's look after the target has aged out.
  std::string a;
  for (int k = 0; k < 80 && a != "SearchPile" && per.pile(); ++k) {
    if (k % 10 == 0) vision(s_.utime);
    a = run(10);
  }
  if (GetParam()) {
    EXPECT_EQ(a, "SearchPile");  // 1 s of its 5 s look used: it looks on
    ASSERT_NE(per.pile(), nullptr);
  } else {
    EXPECT_EQ(per.pile(), nullptr);  // the 6 s between counted: over at once, not looked at again
  }
}

INSTANTIATE_TEST_SUITE_P(OnAndOff, JohNetworkSearchTime, ::testing::Bool());

// Once the camera has placed a pile, driving over other litter near it does not end the
// look for it; driving over the pile does. A place due for a look is the estimate here
// (a report of Flo's is refined the same way: Perception.APileSeenNearItsEstimateMovesTheEstimateToIt).
// Pile places and pile.refine on (both off in config/joh.yaml).
JohConfig with_places_refined() {
  JohConfig c = with_places();
  c.pile_refine_hits = 3;
  return c;
}
class JohNetworkPlacesRefined : public JohNetwork {
 protected:
  JohNetworkPlacesRefined() : JohNetwork(with_places_refined()) {}
};

TEST_F(JohNetworkPlacesRefined, ASightedPileIsDoneOnlyWhenItsOwnLitterIsDrivenOver) {
  vision(s_.utime);
  run(20);
  auto& per = brain_.perception();
  per.pile_taken({3.0, 0.0});
  ASSERT_EQ(stand(cfg_.places.revisit_s + 1), "GoToPile");
  // From (1.2, 0): the pile at (3.3, 0.2) in four frames, a particle at (2.6, -0.4) in two
  // (fewer than look_back.hits: no look back at it).
  s_.odo = {1.2, 0.0, 0.0};
  run(5);
  for (int k = 0; k < 4; ++k) {
    auto m = litter_at(cfg_, s_.utime - 1000 * (4 - k), 2.1, 0.2);
    if (k >= 2) {  // the particle in the same frames as the pile (a frame not showing a target in view costs it hits)
      const auto o = litter_at(cfg_, m.utime, 1.4, -0.4);
      m.n = 2;
      m.u.push_back(o.u[0]), m.v.push_back(o.v[0]), m.floor_x.push_back(o.floor_x[0]), m.floor_y.push_back(o.floor_y[0]);
      m.strength.push_back(o.strength[0]);
    }
    per.on_litter(m, s_.t);
  }
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_NEAR(per.pile()->p.x, 3.3, 0.01);
  EXPECT_NEAR(per.pile()->p.y, 0.2, 0.01);
  EXPECT_EQ(run(5), "Vacuum");
  // Past the particle (the nearer target): it is done, the pile is not.
  s_.odo = {2.6 + cfg_.vacuum_pass_m + 0.05, -0.4, 0.0};
  run(5);
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_NE(per.pile()->place, 0);
  EXPECT_EQ(per.pile()->sighted, 4);
  // Past the pile: done (and a look back at it, seen in four frames, is what is pending).
  s_.odo = {3.3 + cfg_.vacuum_pass_m + 0.05, 0.2, 0.0};
  run(5);
  const auto& ps = per.piles();
  const auto place = std::find_if(ps.begin(), ps.end(), [](const PileEstimate& e) { return e.place != 0; });
  ASSERT_NE(place, ps.end());
  EXPECT_TRUE(place->done);
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_TRUE(per.pile()->look_back);
}

}  // namespace

// Flo's brain in the world, in-process: it finds a wall, follows it within the issue's
// tracking error along straight walls, and leaves piles on open floor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/robots/flo/world_loop.hpp"

namespace {

using flo::test::WorldLoop;

int wall_zone_in_piles(WorldLoop& loop) {
  int n = 0;
  for (const auto& p : loop.world().litter())
    if (p.wall_zone && p.state == cleaning::sim::LitterState::InPile) ++n;
  return n;
}

void report(const char* what, WorldLoop& loop) {
  const auto& st = loop.stats();
  const auto m = loop.world().metrics();
  std::printf("%s: t=%.0f s straight samples %d, wall distance RMS %.4f m (estimate RMS %.4f m), "
              "dumps %llu, piles %zu, wall-zone %d initial %d on floor, in piles %d of %d\n",
              what, loop.world().time(), st.straight_samples, st.rms(), st.est_rms(),
              static_cast<unsigned long long>(loop.brain().blackboard().dumps), loop.world().piles().size(),
              m.litter.wall_zone_initial, m.litter.wall_zone_on_floor, m.litter.in_piles, m.litter.initial);
  for (const auto& p : loop.world().piles())
    std::printf("  pile at (%.2f, %.2f) size %d wall distance %.3f m, clearance to any obstacle %.2f m\n", p.x, p.y,
                p.size, flo::test::wall_distance(loop.world().scenario(), p.x, p.y),
                loop.world().floorPlan().clearance(p.x, p.y));
  std::printf("  collisions (body or wheels touching anything but the floor): %d\n", st.collisions);
  for (const auto& e : loop.world().collisions())
    std::printf("    %.2f s %s against %s at (%.2f, %.2f)\n", e.t, e.part.c_str(), e.other.c_str(), e.x, e.y);
  std::printf("  wall-zone litter in piles: %d of %d (%.1f%%)\n", wall_zone_in_piles(loop), m.litter.wall_zone_initial,
              100.0 * wall_zone_in_piles(loop) / m.litter.wall_zone_initial);
  const auto ms = loop.meter().summary();
  std::printf("  meter: straight-wall samples %d, wall distance RMS %.4f m\n", ms.wall_samples, ms.wall_rms);
  std::printf("  landmarks: reported %d, real %d (precision %.2f), passed %d, passed and reported %d (recall %.2f)\n",
              ms.all.reported, ms.all.real, ms.all.reported ? double(ms.all.real) / ms.all.reported : 0.0, ms.all.passed,
              ms.all.passed_reported, ms.all.passed ? double(ms.all.passed_reported) / ms.all.passed : 0.0);
  for (const auto& [kind, c] : ms.by_kind)
    std::printf("    %-12s reported %3d real %3d passed %3d passed+reported %3d\n", kind.c_str(), c.reported, c.real,
                c.passed, c.passed_reported);
  for (const auto& l : loop.meter().truth())
    if (l.passed && !l.reported) std::printf("    passed, not reported: %s at (%.2f, %.2f)\n", l.kind.c_str(), l.x, l.y);
  auto& net = loop.brain().network();
  for (abba::CmId c = 0; c < net.cm_slots(); ++c)
    for (const auto& e : net.correlations(c))
      std::printf("  corr %s -> %s %.3f%s\n", net.cm_name(c).c_str(), net.fd_name(e.fd).c_str(), e.w,
                  e.fixed ? " (fixed)" : "");
}

// Figure 8's designer links keep their signs after learning.
void expect_figure8_signs(WorldLoop& loop) {
  auto& net = loop.brain().network();
  auto w = [&](const char* cm, const char* fd) { return net.correlation(net.cm_id(cm), net.fd_id(fd)); };
  // Follow->Timer: positive when more than a third of the Follow episodes end at the Timer
  // (Follow rounds inner corners itself, so a front hit ends few of them).
  EXPECT_GT(w("Follow", "Timer"), 0);
  EXPECT_LT(w("DumpLitter", "Timer"), 0);
  EXPECT_LT(w("DumpLitter", "ObstacleOnLeft"), 0);
  EXPECT_GT(w("ReverseTurn", "ObstacleOnLeft"), 0);
  EXPECT_LT(w("Stop", "FrontHit"), 0);
}

TEST(FloClosedLoop, FollowsTheWallsOfAnEmptyRoomAndDumpsOnOpenFloor) {
  WorldLoop loop("config/scenarios/empty.yaml");
  loop.run(180.0);
  report("empty", loop);
  const auto& st = loop.stats();
  ASSERT_GT(st.straight_samples, 3000);  // at least 30 s of straight wall following
  EXPECT_LE(st.rms(), 0.02);
  EXPECT_LE(st.est_rms(), 0.02);
  ASSERT_GE(loop.world().piles().size(), 1u);
  for (const auto& p : loop.world().piles())
    EXPECT_GE(flo::test::wall_distance(loop.world().scenario(), p.x, p.y), 0.4) << "pile at " << p.x << "," << p.y;
  // Announced: a dump_start before each pile report.
  int starts = 0, piles = 0;
  for (const auto& k : st.radio) (k == "dump_start" ? starts : piles) += 1;
  EXPECT_GE(starts, 1);
  EXPECT_GE(piles, 1);
  EXPECT_LE(piles, starts);
  expect_figure8_signs(loop);
}

}  // namespace

namespace {

// The standard lab (furniture, a door, people) over 10 simulated minutes, in-process
// (odometry straight from the encoders, no CAN master): the wall following, the piles and
// the learning as the issue asks. This trajectory (the lab is chaotic: a different first
// tick makes a different run) sweeps less of the wall zone and passes fewer landmarks
// than the whole stack's in flo_stack.udpmc, which asserts the issue's sweeping figure;
// here the bounds are what this run reaches, so that a regression shows.
TEST(FloClosedLoop, SweepsTheLabForTenMinutes) {
  WorldLoop loop("config/scenarios/lab.yaml");
  loop.run(600.0);
  report("lab", loop);
  const auto& st = loop.stats();
  ASSERT_GT(st.straight_samples, 3000);
  EXPECT_LE(st.rms(), 0.02);
  const auto ms = loop.meter().summary();
  ASSERT_GT(ms.wall_samples, 3000);
  EXPECT_LE(ms.wall_rms, 0.02);
  ASSERT_GE(loop.world().piles().size(), 1u);
  for (const auto& p : loop.world().piles())
    EXPECT_GE(flo::test::wall_distance(loop.world().scenario(), p.x, p.y), 0.4) << "pile at " << p.x << "," << p.y;
  // 94% since the sonar's fan has nine rays and the front-left rules turn Flo from the
  // cabinet at the start (68% before, when this path's first Timer ran out at the start of
  // the north wall's desk and its dump turned out under the desk; the stack's path: 98%).
  EXPECT_GE(wall_zone_in_piles(loop), 0.6 * loop.world().metrics().litter.wall_zone_initial);
  ASSERT_GE(ms.all.reported, 10);
  ASSERT_GE(ms.all.passed, 10);
  EXPECT_GE(double(ms.all.real) / ms.all.reported, 0.8);
  EXPECT_GE(double(ms.all.passed_reported) / ms.all.passed, 0.7);  // 0.83 measured (precision 0.81)
  expect_figure8_signs(loop);
}

// A stuck whisker (the scenario's fault) while following the wall: its confidence falls,
// ObstacleOnLeft's with it, and Flo stops instead of following blind.
TEST(FloClosedLoop, AStuckWhiskerIsNoticedAndFloStops) {
  auto sc = cleaning::sim::loadScenario(flo::test::source("config/scenarios/empty.yaml"));
  sc.faults.push_back({"flo", "left_rear", "stuck", 40.0, 1e6, "test"});
  WorldLoop loop(std::move(sc));
  loop.run(40.0);
  auto& net = loop.brain().network();
  const auto wall = net.fd_id("ObstacleOnLeft");
  ASSERT_EQ(loop.brain().active(), "Follow");
  ASSERT_EQ(net.confidence(wall), 1.0);
  double noticed = -1;
  for (int i = 0; i < 3000 && noticed < 0; ++i) {
    loop.tick();
    if (!loop.brain().whiskers().healthy(1)) noticed = loop.world().time();
  }
  ASSERT_GT(noticed, 40.0) << "never noticed";
  std::printf("stuck at 40 s, noticed at %.2f s\n", noticed);
  EXPECT_TRUE(loop.brain().whiskers().healthy(0));
  loop.run(1.0);
  EXPECT_LT(net.confidence(wall), 0.5);
  EXPECT_EQ(loop.brain().halted(), "whisker left_rear stuck");
  const auto p0 = loop.world().truth().robots[loop.robot()].pose;
  loop.run(5.0);
  const auto p1 = loop.world().truth().robots[loop.robot()].pose;
  EXPECT_LT(std::hypot(p1.x - p0.x, p1.y - p0.y), 0.01);
  EXPECT_LT(std::abs(std::remainder(p1.theta - p0.theta, 2 * M_PI)), 0.01);
}

}  // namespace

namespace {

// A corridor 1.4 m wide has no open floor (every sonar clear by 0.6 m): the dump gives up
// after dump.give_up_s, and Flo sweeps on with its load instead of searching for ever.
TEST(FloClosedLoop, ADumpWithoutOpenFloorGivesUpAndFloSweepsOn) {
  auto sc = cleaning::sim::parseScenario(R"(
name: narrow
floor: [0, 0, 6, 1.5]
walls:
  - {from: [0, 0], to: [6, 0]}
  - {from: [6, 0], to: [6, 1.5]}
  - {from: [6, 1.5], to: [0, 1.5]}
  - {from: [0, 1.5], to: [0, 0]}
litter: {wall_zone: 20, open_floor: 0}
robots:
  - {name: flo, kind: flo, pose: [3.0, 0.34, 0]}
)",
                                         "narrow");
  auto cfg = flo::test::load_config();
  cfg.dump_give_up_s = 40.0;
  WorldLoop loop(std::move(sc), cfg);
  auto& net = loop.brain().network();
  double dump_at = -1, follow_after = -1;
  for (int i = 0; i < 15000 && follow_after < 0; ++i) {
    loop.tick();
    const std::string a = loop.brain().active();
    if (dump_at < 0 && a == "DumpLitter") dump_at = loop.world().time();
    if (dump_at >= 0 && a == "Follow") follow_after = loop.world().time();
  }
  ASSERT_GT(dump_at, 0) << "the Timer never expired";
  ASSERT_GT(follow_after, dump_at) << "still dumping at " << loop.world().time() << " s";
  EXPECT_GT(follow_after - dump_at, 40.0 - 1.0);
  EXPECT_EQ(loop.brain().blackboard().dumps, 0u);
  EXPECT_EQ(loop.brain().blackboard().dumps_given_up, 1u);
  EXPECT_TRUE(loop.world().piles().empty());
  EXPECT_LT(net.confidence(net.fd_id("Timer")), 0.5);
}

}  // namespace

namespace {

// A door opening into the room, as the lab's: following the wall Flo meets the open leaf
// at its hinge, follows it to its end and round it; there it knows the door and leaves it
// instead of following the leaf's other side out through the doorway.
TEST(FloClosedLoop, AnOpenDoorIsRecognisedAndNotGoneThrough) {
  auto sc = cleaning::sim::parseScenario(R"(
name: inward_door
floor: [0, 0, 5, 5.6]
walls:
  - {from: [0, 0], to: [5, 0]}
  - {from: [5, 0], to: [5, 4]}
  - {from: [5, 4], to: [3.9, 4]}
  - {from: [3.0, 4], to: [0, 4]}
  - {from: [0, 4], to: [0, 0]}
  - {from: [2.0, 4], to: [2.0, 5.5]}
  - {from: [2.0, 5.5], to: [5, 5.5]}
  - {from: [5, 5.5], to: [5, 4]}
doors:
  - name: out
    hinge: [3.0, 4.0]
    closed_heading_deg: 0
    width: 0.9
    swing_deg: -90
    swing_time_s: 1
    period_s: 1000
    schedule:
      - {t: 0, open: true}
litter: {wall_zone: 20, open_floor: 0}
robots:
  - {name: flo, kind: flo, pose: [1.0, 3.66, 0]}
)",
                                         "inward_door");
  auto cfg = flo::test::load_config();
  cfg.leave_doors = true;
  WorldLoop loop(std::move(sc), cfg);
  double max_y = 0;
  for (int i = 0; i < 6000; ++i) {
    loop.tick();
    max_y = std::max(max_y, loop.world().truth().robots[loop.robot()].pose.y);
  }
  EXPECT_GE(loop.brain().doors_left(), 1u);
  EXPECT_LT(max_y, 3.9) << "Flo went through the doorway";
}

}  // namespace

namespace {

// A 4 m by 5 m room of four walls and what `rest` (scenario YAML) puts in it.
cleaning::sim::Scenario room_4_by_5(const std::string& name, const std::string& rest) {
  return cleaning::sim::parseScenario("name: " + name + R"(
floor: [0, 0, 4, 5]
walls:
  - {from: [0, 0], to: [4, 0]}
  - {from: [4, 0], to: [4, 5]}
  - {from: [4, 5], to: [0, 5]}
  - {from: [0, 5], to: [0, 0]}
)" + rest,
                                      name);
}

// Cabinets as the lab's: 5.5 cm off the wall, with sides of 0.45 m between the wall and
// their front. Following round one, Flo passes an inner corner (wall to side), an outer
// corner (side to front), another outer corner and, after a side shorter than Flo is long,
// the inner corner where that side meets the wall again: all four are reported.
TEST(FloClosedLoop, TheCornersOfACabinetAgainstTheWallAreReported) {
  auto sc = room_4_by_5("cabinets", R"(
cabinets:
  - {center: [2.0, 0.28], size: [0.8, 0.45]}
  - {center: [0.28, 3.0], size: [0.45, 1.0]}
litter: {wall_zone: 20, open_floor: 0}
robots:
  - {name: flo, kind: flo, pose: [3.71, 1.5, -90]}
)");
  WorldLoop loop(std::move(sc));
  loop.run(150.0);
  report("cabinets", loop);
  int corners_passed = 0, corners_reported = 0;
  for (const auto& l : loop.meter().truth())
    if (l.passed && (l.kind == "inner_corner" || l.kind == "outer_corner")) {
      ++corners_passed;
      corners_reported += l.reported;
    }
  ASSERT_GE(corners_passed, 8);
  EXPECT_GE(corners_reported, 0.9 * corners_passed);
  const auto ms = loop.meter().summary();
  EXPECT_GE(ms.all.real, 0.9 * ms.all.reported);
}

}  // namespace

namespace {

// Seeking its first wall, Flo drives at a cabinet whose corner lies between the front-left
// whisker (0.10 m left of the centre) and the body's side (0.18 m): no whisker and no
// forward beam looks there (the lab's start, cabinet[2]). The front-left sonar's echo of
// the cabinet's face turns it right before the body meets the corner; without that rule
// the body strikes it.
cleaning::sim::Scenario blind_spot_cabinet() {
  return room_4_by_5("blind_spot", R"(
cabinets:
  - {center: [0.28, 3.0], size: [0.45, 1.0]}
litter: {wall_zone: 0, open_floor: 0}
robots:
  - {name: flo, kind: flo, pose: [0.62, 1.0, 90]}
)");
}

TEST(FloClosedLoop, AnEdgeInTheFrontBlindSpotIsTurnedAwayFromBySonar) {
  flo::FloConfig on = flo::test::load_config();
  EXPECT_GT(on.seek_ahead_left, 0.0) << "on in config/flo.yaml";
  WorldLoop loop(blind_spot_cabinet(), on);
  loop.run(20.0);
  for (const auto& e : loop.world().collisions())
    ADD_FAILURE() << e.t << " s " << e.part << " against " << e.other << " at (" << e.x << ", " << e.y << ")";
  EXPECT_EQ(loop.stats().collisions, 0);
  // It went on to follow the cabinet: its left whiskers found a wall.
  EXPECT_GT(loop.brain().blackboard().last_wall_t, 0.0);

  flo::FloConfig off = flo::test::load_config();
  off.seek_ahead_left = 0;
  WorldLoop blind(blind_spot_cabinet(), off);
  blind.run(20.0);
  EXPECT_GE(blind.stats().collisions, 1) << "the corner was not in the blind spot: the test shows nothing";
}

}  // namespace

namespace {

// Driving out to dump, Flo heads for an edge between the front-left whisker and the body's
// side (a cabinet's corner 0.14 m left of its line): the front-left sonar's echo turns it on
// the spot before its body's corner meets the edge; without that rule the body strikes it.
// Flo follows the south wall westwards and its Timer is made to expire at 1 s: it turns
// right to face north at x = 2.79 and drives out towards the cabinet's south-east corner.
struct DumpOutcome {
  int collisions = 0;
  double turn_x = 0;  // where the way out began
};

DumpOutcome dump_towards_an_edge(double ahead_left_m) {
  auto sc = room_4_by_5("dump_edge", R"(
cabinets:
  - {center: [2.15, 1.6], size: [1.0, 0.6]}
litter: {wall_zone: 0, open_floor: 0}
robots:
  - {name: flo, kind: flo, pose: [3.0, 0.34, 180]}
)");
  auto cfg = flo::test::load_config();
  cfg.dump_ahead_left = ahead_left_m;
  WorldLoop loop(std::move(sc), cfg);
  auto& net = loop.brain().network();
  loop.run(1.0);
  net.set_fd_value(net.fd_id("Timer"), 1.0);
  DumpOutcome out;
  for (int i = 0; i < 1500; ++i) {
    loop.tick();
    const auto& p = loop.world().truth().robots[loop.robot()].pose;
    if (out.turn_x == 0 && std::sin(p.theta) > 0.99) out.turn_x = p.x;
  }
  out.collisions = loop.stats().collisions;
  for (const auto& e : loop.world().collisions())
    std::printf("  ahead_left %.2f: %.2f s %s against %s at (%.2f, %.2f)\n", ahead_left_m, e.t, e.part.c_str(),
                e.other.c_str(), e.x, e.y);
  return out;
}

TEST(FloClosedLoop, DrivingOutAnEdgeInTheFrontBlindSpotIsTurnedAwayFromBySonar) {
  const auto blind = dump_towards_an_edge(0.0);
  ASSERT_GT(blind.turn_x, 0) << "the dump never turned to face north";
  // The edge (x = 2.65) lies between the whisker's line and the body's side.
  EXPECT_GT(blind.turn_x - 2.65, 0.11);
  EXPECT_LT(blind.turn_x - 2.65, 0.17);
  EXPECT_GE(blind.collisions, 1) << "the corner was not in the blind spot: the test shows nothing";
  const double on = flo::test::load_config().dump_ahead_left;
  EXPECT_GT(on, 0.0) << "on in config/flo.yaml";
  const auto seen = dump_towards_an_edge(on);
  EXPECT_EQ(seen.collisions, 0);
}

}  // namespace

// Scenario files: every shipped scenario loads and builds; every kind of mistake is
// reported with the file, the line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "sim/world/floor_plan.hpp"
#include "sim/world/world.hpp"
#include "sim/world/yaml_reader.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string buildError(const std::string& yaml) {
  return errorOf([&] { World w(parseScenario(yaml, "bad.yaml")); });
}

TEST(Scenario, ShippedScenariosLoadAndBuild) {
  for (const char* name : {"lab.yaml", "empty.yaml", "corridor.yaml", "door.yaml", "abcd.yaml"}) {
    SCOPED_TRACE(name);
    World w(loadScenario(test::scenarioPath(name)));
    EXPECT_EQ(w.robotCount(), 2);
    EXPECT_EQ(w.robotKind(w.robotIndex("flo")), RobotKind::Flo);
    EXPECT_EQ(w.robotKind(w.robotIndex("joh")), RobotKind::Joh);
    EXPECT_GT(w.metrics().litter.initial, 0);
  }
}

TEST(Scenario, LabHasHundredsOfParticlesAlongWallsAndOnOpenFloor) {
  World w(loadScenario(test::scenarioPath("lab.yaml")));
  const auto c = w.metrics().litter;
  EXPECT_EQ(c.initial, 400);
  EXPECT_EQ(c.wall_zone_initial, 250);
  EXPECT_EQ(c.on_floor, 400);
  const auto& plan = w.floorPlan();
  for (const auto& p : w.litter()) {
    EXPECT_EQ(p.wall_zone, plan.wallDistance(p.x, p.y) < 0.4);
    EXPECT_GE(plan.clearance(p.x, p.y), 0.02 - 0.011);  // raster resolution 1 cm
    EXPECT_TRUE(plan.reachable(p.x, p.y));
    EXPECT_LT(p.y, 8.0);  // inside the lab, not in the corridor behind the closed door
  }
  EXPECT_EQ(w.scenario().people.size(), 2u);
  EXPECT_EQ(w.scenario().doors.size(), 1u);
  EXPECT_GT(w.scenario().cables.size(), 0u);
}

// The corridor behind the lab's door: not the lab's floor (no litter is placed there),
// but floor a robot gets to through the open door (its walls are landmarks Flo may feel).
TEST(Scenario, TheCorridorIsReachableOnlyThroughTheDoor) {
  World w(loadScenario(test::scenarioPath("lab.yaml")));
  const auto& plan = w.floorPlan();
  EXPECT_TRUE(plan.reachable(5.0, 1.0));
  EXPECT_TRUE(plan.reachableThroughDoors(5.0, 1.0));
  EXPECT_FALSE(plan.reachable(8.0, 9.0));  // the corridor
  EXPECT_TRUE(plan.reachableThroughDoors(8.0, 9.0));
  EXPECT_FALSE(plan.reachableThroughDoors(5.0, 9.0));  // beyond the corridor's end wall at x 6.5
}

TEST(Scenario, LitterPlacementDependsOnSeed) {
  Scenario a = loadScenario(test::scenarioPath("lab.yaml"));
  Scenario b = a;
  b.litter.seed += 1;
  World wa(a), wb(b), wa2(a);
  EXPECT_NE(wa.litter()[0].x, wb.litter()[0].x);
  EXPECT_EQ(wa.litter()[0].x, wa2.litter()[0].x);
}

TEST(ScenarioErrors, MissingFileNamesIt) {
  EXPECT_THAT(errorOf([] { loadScenario("/nonexistent/x.yaml"); }), HasSubstr("/nonexistent/x.yaml"));
}

TEST(ScenarioErrors, SyntaxErrorNamesFileAndLine) {
  EXPECT_THAT(errorOf([] { parseScenario("name: a\nfloor: [0, 0\nrobots: []\n", "s.yaml"); }), HasSubstr("s.yaml:"));
}

TEST(ScenarioErrors, UnknownKeyNamesFileLineAndKey) {
  const std::string e = errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [1, 1, 0], wheelz: 3}\n"); });
  EXPECT_THAT(e, HasSubstr("room.yaml:10: key 'robots[0].wheelz': unknown key"));
}

TEST(ScenarioErrors, MissingKeyNamesItsParent) {
  const std::string e = errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: flo}\n"); });
  EXPECT_THAT(e, HasSubstr("room.yaml:10: key 'robots[0].pose': missing"));
}

TEST(ScenarioErrors, BadValueNamesKey) {
  EXPECT_THAT(errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [1, one, 0]}\n"); }),
              HasSubstr("key 'robots[0].pose[1]': expected a number, got 'one'"));
  EXPECT_THAT(errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [1, 1]}\n"); }),
              HasSubstr("key 'robots[0].pose': expected a sequence of 3 numbers"));
  EXPECT_THAT(errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: robot, pose: [1, 1, 0]}\n"); }),
              HasSubstr("key 'robots[0].kind': expected 'flo' or 'joh'"));
  EXPECT_THAT(errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [1, 1, 0], mass: -3}\n"); }),
              HasSubstr("key 'robots[0].mass': value -3 is outside"));
  EXPECT_THAT(
      errorOf([] { test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [1, 1, 0], track: 0.15, wheel_width: 0.18}\n"); }),
      HasSubstr("room.yaml:10: key 'robots[0].wheel_width': must be below the track"));
  EXPECT_THAT(errorOf([] { test::room(5, "lighting: {keys: [[0, 1], [0, 2]]}\nrobots: []\n"); }),
              HasSubstr("key 'lighting.keys[1]': lighting key times must increase"));
  EXPECT_THAT(errorOf([] {
                test::room(5, "robots:\n  - {name: a, kind: flo, pose: [1, 1, 0]}\n  - {name: a, kind: joh, pose: [3, 3, 0]}\n");
              }),
              HasSubstr("key 'robots[1].name': duplicate robot name 'a'"));
}

TEST(ScenarioErrors, RobotInsideObstacle) {
  const std::string yaml = test::roomYaml(5,
                                          "desks:\n  - {center: [2.0, 2.0], size: [1.4, 0.7]}\n"
                                          "robots:\n  - {name: flo, kind: flo, pose: [1.35, 2.3, 0]}\n");
  const std::string e = buildError(yaml);
  EXPECT_THAT(e, HasSubstr("bad.yaml:12: key 'robots[0].pose': robot 'flo' is inside desk leg at bad.yaml:10"));
  EXPECT_THAT(buildError(test::roomYaml(5, "robots:\n  - {name: flo, kind: flo, pose: [0.2, 2, 0]}\n")),
              HasSubstr("key 'robots[0].pose': robot 'flo' is inside wall"));
  EXPECT_THAT(buildError(test::roomYaml(5, "robots:\n  - {name: a, kind: flo, pose: [2, 2, 0]}\n"
                                           "  - {name: b, kind: joh, pose: [2.3, 2.1, 0]}\n")),
              HasSubstr("key 'robots[1].pose': robot 'b' overlaps robot 'a'"));
}

TEST(ScenarioErrors, RobotWhereADoorSwings) {
  const std::string yaml = test::roomYaml(5,
                                          "doors:\n  - {name: d, hinge: [2, 0.05], closed_heading_deg: 0, swing_deg: 90,"
                                          " schedule: [{t: 5, open: true}]}\n"
                                          "robots:\n  - {name: flo, kind: flo, pose: [2.45, 0.5, 0]}\n");
  EXPECT_THAT(buildError(yaml), HasSubstr("key 'robots[0].pose': robot 'flo' stands where door 'd' swings"));
}

TEST(ScenarioErrors, ParticleInsideObstacle) {
  const std::string yaml = test::roomYaml(5,
                                          "cabinets:\n  - {center: [2.5, 0.3], size: [1.0, 0.5]}\n"
                                          "litter:\n  points: [[1.0, 1.0], [2.6, 0.4]]\n"
                                          "robots:\n  - {name: flo, kind: flo, pose: [2.5, 2.5, 0]}\n");
  EXPECT_THAT(buildError(yaml), HasSubstr("bad.yaml:12: key 'litter.points[1]': litter particle inside cabinet at bad.yaml:10"));
}

TEST(ScenarioErrors, LitterThatCannotBePlaced) {
  const std::string yaml = test::roomYaml(2, "litter:\n  open_floor: 10\n  wall_zone_m: 1.5\n"
                                             "robots:\n  - {name: flo, kind: flo, pose: [1, 1, 0]}\n");
  EXPECT_THAT(buildError(yaml), HasSubstr("key 'litter': could place only 0 of 10 open-floor litter particles"));
}

TEST(ScenarioErrors, UnknownRobotName) {
  World w(test::room(5, "robots:\n  - {name: flo, kind: flo, pose: [2, 2, 0]}\n"));
  EXPECT_THROW(w.robotIndex("bob"), std::out_of_range);
  EXPECT_THROW(w.setWheelCommand(3, 0, 0), std::out_of_range);
  EXPECT_THROW(w.cameraModel(0), std::logic_error);
}

}  // namespace
}  // namespace cleaning::sim

#pragma once
// A scenario: the laboratory, its furniture, people, doors, lighting, litter and the two
// robots, as plain structs parsed from YAML (config/scenarios/*.yaml). Units: metres,
// seconds, radians inside (degrees in the files, keys ending in _deg).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/world/camera/camera_model.hpp"
#include "sim/world/camera/marker.hpp"
#include "sim/world/types.hpp"

namespace cleaning::sim {

struct Vec2 {
  double x = 0, y = 0;
};

struct WallSpec {
  Vec2 from, to;
  double thickness = 0.10, height = 2.4;
};

// A box standing on the floor (cabinet, equipment, book, desk top when z0 > 0).
struct BoxSpec {
  std::string kind;  // for the map and errors: "cabinet", "equipment", "book", ...
  Vec2 center, size;
  double heading = 0, z0 = 0, height = 1.0;
  int shade = 150;
  std::string where;  // "file:line: key '...'" for errors
};

struct DeskSpec {
  Vec2 center, size{1.4, 0.7};
  double heading = 0, height = 0.72, top_thickness = 0.03, leg_radius = 0.025;
  std::string where;
};

struct ChairSpec {
  Vec2 center, size{0.45, 0.45};
  double heading = 0, seat_height = 0.45, back_height = 0.9, leg_radius = 0.012;
  std::string where;
};

struct PoleSpec {
  Vec2 center;
  double radius = 0.05, height = 2.4;
  std::string where;
};

// A cable lying on the floor: a polyline of thin low boxes that wheels can roll over.
struct CableSpec {
  std::vector<Vec2> points;
  double width = 0.015, height = 0.012;
};

struct DoorSpec {
  std::string name;
  Vec2 hinge;
  double closed_heading = 0;   // direction from the hinge along the closed leaf
  double width = 0.9, thickness = 0.04, height = 2.0;
  double swing = 1.5708;       // signed opening angle (counter-clockwise positive)
  double swing_time_s = 2.0;
  bool initially_open = false;
  struct Event {
    double t;
    bool open;
  };
  std::vector<Event> schedule;  // toggles at these times
  double period_s = 0;          // schedule repeats when > 0
};

struct PersonSpec {
  std::string name;
  std::vector<Vec2> path;
  double speed = 0.8, radius = 0.22, height = 1.7, pause_s = 0, start_delay_s = 0;
  bool loop = true;  // false: walk back and forth
};

struct LightingSpec {
  struct Key {
    double t, brightness;
  };
  std::vector<Key> keys{{0.0, 1.0}};  // piecewise linear
  double period_s = 0;                 // repeats when > 0
};

struct LitterSpec {
  uint64_t seed = 0;          // 0: the scenario seed
  int wall_zone_count = 0;    // placed within wall_zone_m of a wall
  int open_floor_count = 0;   // placed farther than wall_zone_m from walls
  double wall_zone_m = 0.4;
  double min_clearance_m = 0.02;  // from any obstacle
  double particle_radius_m = 0.008;
  std::vector<Vec2> points;   // placed exactly (tests)
  std::vector<std::string> point_where;
  std::string where;
};

struct WhiskerSpec {
  std::string name;
  Vec2 mount;          // robot frame
  double angle = 0;    // robot frame
  double length = 0.2, height = 0.03;
};

struct SonarSpec {
  std::vector<double> angles;  // bearings in the robot frame
  double ring_radius = 0.2, height = 0.25, max_range = 3.0, min_range = 0.05;
  double beam_width = 0.35, noise_sd = 0.01;
  // The cone as a fan of rays 2.5 deg apart: a real transducer hears a chair leg (3 cm)
  // anywhere in its cone, and three rays 10 deg apart let one through between them at 0.3 m.
  int rays_per_beam = 9;
};

struct BrushSpec {
  Vec2 center{-0.25, 0.05};  // robot frame: behind the robot, reaching past its left side
  Vec2 size{0.10, 0.50};
  int capacity = 150;
  double pile_radius = 0.06;  // a pile of n particles spreads to about pile_radius*sqrt(n/50)
};

struct VacuumSpec {
  Vec2 center{0.0, 0.0};
  double radius = 0.10;
  double wall_margin = 0.35;  // the nozzle cannot reach litter this close to walls and furniture
};

struct RobotSpec {
  std::string name;
  RobotKind kind = RobotKind::Flo;
  Pose2 pose;
  double mass = 12.0, length = 0.40, width = 0.36, body_height = 0.30, ground_clearance = 0.03;
  double wheel_radius = 0.05, track = 0.34, wheel_radius_mismatch = 0.0, motor_max_torque = 3.0;
  double wheel_width = 0.03;  // the tyre: a wheel seen from above is 2r long and this wide
  std::vector<WhiskerSpec> whiskers;
  SonarSpec sonar;
  bool has_bumper = false;
  std::optional<BrushSpec> brush;
  std::optional<VacuumSpec> vacuum;
  std::optional<CameraModel> camera;
  std::optional<MarkerGeometry> marker;
  std::string where;  // of its pose
};

struct PhysicsSpec {
  double step_s = 0.001;
  // dWorldStep (exact, repeatable as is) or dWorldQuickStep (iterative; its random
  // constraint order is seeded per world). Each robot is a small island, so the exact
  // solver is both cheaper here (about 13 against 16 us a step in the lab) and closer
  // to rolling without slip (0.3% against 0.8% distance lost).
  bool quick_step = false;
  int iterations = 20;
  double wheel_friction = 0.9, wheel_slip = 0.0005, body_friction = 0.3;
  double tool_period_s = 0.01;  // brush, vacuum and metrics update period
  // Contacts pull penetrating bodies apart at erp*depth/dt, unbounded in ODE by default:
  // 5 cm of penetration (a robot squeezed by a kinematic door) is 15 m/s. Capped well
  // above what resting and rolling contacts need (a mm of depth is 0.3 m/s); 0: no cap.
  double max_correcting_vel = 0.5;
  // People and doors stop for a robot in their way (give_way.hpp); false: they walk and
  // swing on regardless, as before 2026-12 (for comparing runs).
  bool give_way = true;
  // The wheels roll on spheres; what stands on the floor (legs, walls, people, the other
  // robot) meets each wheel's tyre outline (RobotSpec::wheel_width). false: it meets only
  // the chassis, the tyres passing through.
  bool wheels_touch_obstacles = true;
};

// An injected sensor fault. `stuck`: from at_s (until until_s) the whisker reads what it
// read at at_s, whatever it touches (a jammed whisker).
struct FaultSpec {
  std::string robot, whisker, mode = "stuck";
  double at_s = 0, until_s = 1e300;
  std::string where;
};

struct Scenario {
  std::string name, source;
  uint64_t seed = 1;
  double xmin = 0, ymin = 0, xmax = 10, ymax = 8;  // the floor
  PhysicsSpec physics;
  std::vector<WallSpec> walls;
  std::vector<DoorSpec> doors;
  std::vector<DeskSpec> desks;
  std::vector<ChairSpec> chairs;
  std::vector<BoxSpec> boxes;  // cabinets, equipment, books
  std::vector<CableSpec> cables;
  std::vector<PoleSpec> poles;
  std::vector<PersonSpec> people;
  LightingSpec lighting;
  LitterSpec litter;
  std::vector<RobotSpec> robots;
  std::vector<FaultSpec> faults;
};

// Defaults for a robot of each kind (Flo: whiskers and brush; Joh: bumper, vacuum, camera).
RobotSpec defaultRobot(RobotKind kind);

// Throws ScenarioError naming file, line and key.
Scenario loadScenario(const std::string& path);
Scenario parseScenario(const std::string& yaml_text, const std::string& name);

}  // namespace cleaning::sim

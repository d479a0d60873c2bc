#pragma once
// Plain value types the world hands out: poses, sensor readings, truth and metrics.
#include <cstdint>
#include <string>
#include <vector>

namespace cleaning::sim {

struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

enum class RobotKind { Flo, Joh };
enum class Side { Left = 0, Right = 1 };

struct WheelReading {
  double position_rad = 0;  // accumulated, forward positive
  double velocity_rad_s = 0;
};

// A proportional whisker: distance along the whisker to the touched surface (its length
// when touching nothing); deflection = (length - distance) / length, 0 when free.
struct WhiskerReading {
  std::string name;
  double distance_m = 0, length_m = 0, deflection = 0;
  bool touching = false;
};

struct SonarReading {
  double angle_rad = 0;  // bearing in the robot frame
  double range_m = 0;    // max range when there is no echo
  bool echo = false;
};

struct BumpReading {
  bool pressed = false;
  double angle_rad = 0;  // bearing of the contact in the robot frame
};

enum class LitterState : uint8_t { Floor = 0, InBrush = 1, InPile = 2, Vacuumed = 3 };

struct Particle {
  double x = 0, y = 0;
  LitterState state = LitterState::Floor;
  bool wall_zone = false;  // initially within the wall zone
  int pile = -1;           // pile index once dumped
  int holder = -1;         // robot whose brush carries it
  double bx = 0, by = 0;   // position in the holder's frame while carried
};

struct RobotTruth {
  std::string name;
  RobotKind kind = RobotKind::Flo;
  Pose2 pose;
  double speed_m_s = 0, turn_rate_rad_s = 0;
  bool tool_on = false;
  int tool_load = 0;  // particles in the brush / vacuumed so far
};

struct PersonTruth {
  std::string name;
  Pose2 pose;
  double gave_way_s = 0;  // time so far it stood waiting for a robot in its way
};

struct DoorTruth {
  std::string name;
  double open = 0;        // 0 closed .. 1 open
  double gave_way_s = 0;  // time so far it stood still for a robot in its swing
};

struct Truth {
  double t = 0;
  std::vector<RobotTruth> robots;
  std::vector<PersonTruth> people;
  std::vector<DoorTruth> doors;
  double brightness = 1;
};

struct LitterCounts {
  int initial = 0, on_floor = 0, in_brush = 0, in_piles = 0, vacuumed = 0;
  int wall_zone_initial = 0, wall_zone_on_floor = 0;
  int piles = 0;
};

struct RobotMetrics {
  std::string name;
  double distance_m = 0;
  int collisions = 0;
  double coverage_m2 = 0;
  int upsets = 0;             // UpsetEvents: should stay 0
  double max_speed_m_s = 0;   // the chassis' fastest over the floor, any cause
};

// A robot thrown (faster over the floor than anything in the lab can drive or push it)
// or tipped over (its top more than 30 degrees from up). Neither should happen: each is a
// physics defect to look into, so the world names it rather than let it pass as a stall.
struct UpsetEvent {
  double t = 0;
  std::string robot, what;  // what: "thrown" or "tipped"
  Pose2 pose;
  double speed_m_s = 0, tilt_rad = 0;
};

// The start of a collision (a robot's chassis or wheel against anything but the floor and
// cables): what it touched, by name and scenario line, so that each can be looked into.
struct CollisionEvent {
  double t = 0;
  std::string robot, part;  // part: "chassis", "left wheel" or "right wheel"
  std::string other;        // e.g. "chair leg at lab.yaml:40", "person alice", "robot joh"
  double x = 0, y = 0;      // the contact point
  Pose2 pose;               // the robot's
};

struct Metrics {
  double t = 0;
  LitterCounts litter;
  std::vector<RobotMetrics> robots;
};

}  // namespace cleaning::sim

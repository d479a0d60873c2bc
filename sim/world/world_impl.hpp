#pragma once
// Private state of World, shared by world*.cpp. Not part of the library's interface.
#include <ode/ode.h>

#include <deque>
#include <map>
#include <memory>
#include <mrpt/random/RandomGenerators.h>
#include <optional>

#include "sim/world/actors.hpp"
#include "sim/world/camera/renderer.hpp"
#include "sim/world/floor_plan.hpp"
#include "sim/world/litter.hpp"
#include "sim/world/world.hpp"

namespace cleaning::sim {

// Collision categories: static geometry, actors and the floor only ever meet robots.
enum : unsigned long {
  kCatFloor = 1,
  kCatStatic = 2,
  kCatActor = 4,
  kCatRobot = 8,
  kCatRay = 16,
  kCatCable = 32,
};

struct GeomTag {
  // Wheel: the sphere that rolls on the floor and cables; Tyre: the wheel's outline seen from
  // above (2r long, the tyre's width), on the chassis, which is what touches what stands there.
  enum Kind { Floor, Static, Cable, Door, Person, Chassis, Wheel, Tyre, Caster, Bumper } kind;
  int robot = -1;  // owner for robot parts
  int side = -1;   // wheel side
  int actor = -1;  // a person's or a door's index
  int obstacle = -1;  // a static obstacle's: into the plan's boxes, then its cylinders
};

// One robot's bodies and run-time state (robot_body.cpp builds it).
struct RobotRt {
  RobotSpec spec;
  dBodyID chassis = nullptr;
  dBodyID wheel[2] = {nullptr, nullptr};
  dJointID hinge[2] = {nullptr, nullptr};
  dGeomID chassis_geom = nullptr, bumper_geom = nullptr;
  dGeomID wheel_geom[2] = {nullptr, nullptr};
  dGeomID tyre_geom[2] = {nullptr, nullptr};  // null with physics.wheels_touch_obstacles false
  dGeomID caster_geom[2] = {nullptr, nullptr};
  double wheel_radius[2] = {0, 0};  // actual (with the mismatch)
  double cmd[2] = {0, 0};
  bool enabled[2] = {true, true};
  bool tool_on = false;
  double wheel_pos[2] = {0, 0}, last_angle[2] = {0, 0};
  // contacts of the last step
  bool bump = false;
  double bump_x = 0, bump_y = 0;
  int bump_n = 0;
  std::map<dGeomID, double> last_contact;  // other geom -> last time in contact
  int collisions = 0;
  // metrics
  double distance = 0;
  Pose2 last_metric_pose;
  std::vector<Pose2> path;
  cv::Mat coverage;  // CV_8U cells touched by the body
  int vacuumed = 0;
  bool upset = false;  // inside an UpsetEvent (thrown or tipped) now
  int upsets = 0;
  double max_speed = 0;
  // camera
  std::unique_ptr<CameraRenderer> renderer;
};

struct World::Impl {
  Scenario scenario;
  std::unique_ptr<FloorPlan> plan;
  std::unique_ptr<Litter> litter;
  dWorldID world = nullptr;
  dSpaceID space = nullptr, static_space = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID floor = nullptr, ray = nullptr;
  std::deque<GeomTag> tags;  // stable addresses for dGeomSetData
  std::vector<RobotRt> robots;
  struct Actor {
    dBodyID body = nullptr;
    dGeomID geom = nullptr;
    uint64_t walked = 0;  // a person: steps of its schedule walked (it lags sim time while it waits)
    double open = 0;      // a door: how open it stands, 0 closed .. 1 open
    double gave_way_s = 0;  // time spent held back by a robot in the way
    double waiting_s = 0;   // this wait so far
    bool around = false;    // a person stepping around a robot: passes it without contact
  };
  std::vector<Actor> people, doors;
  uint64_t steps = 0;
  double dt = 0.001;
  int tool_every = 10;      // steps between tool/metrics updates
  unsigned long ode_rand = 0;  // ODE's global random state, kept per world
  mrpt::random::CRandomGenerator sensor_rng;
  static constexpr double kCoverageCell = 0.02;
  // Upsets: a robot drives at 0.3 m/s at most and people, who give way, no longer push
  // it (a squeeze threw Joh at 1.45 m/s in one run, 18.9 in another); climbing a cable or
  // a book tilts it a few degrees.
  static constexpr double kThrownSpeed = 1.0, kTippedTilt = 0.5236;
  mutable cv::Mat marker_texture;
  // Per scenario fault: the reading it froze (stuck whisker), set at its at_s.
  std::vector<std::optional<WhiskerReading>> frozen;
  std::vector<int> fault_robot;
  void updateFaults();
  std::vector<UpsetEvent> upset_events;
  void checkUpsets();
  std::vector<CollisionEvent> collision_events;
  std::string describe(const GeomTag& t) const;  // what a collision was with, by name
  std::vector<WhiskerReading> whiskerReadings(int robot) const;

  explicit Impl(Scenario s);
  ~Impl();

  GeomTag* tag(GeomTag t) {
    tags.push_back(t);
    return &tags.back();
  }
  void buildStatic();
  void buildActors();
  void buildRobot(const RobotSpec& spec, int index);
  // Places people and doors for the next step; with `advance`, each moves on by its
  // schedule unless that would bring it into a robot (give_way.hpp).
  void placeActors(bool advance);
  ActorState personNow(size_t i) const;
  ActorState doorNow(size_t i) const;
  void nearCallback(dGeomID a, dGeomID b);
  void updateTools();
  void updateMetrics(bool sample_path);
  Pose2 pose(int robot) const;
  RobotRt& robot(int i);
  const RobotRt& robot(int i) const;
  // Closest hit along a ray (metres), ignoring the robot `self`, or nothing.
  std::optional<double> castRay(const double origin[3], const double dir[3], double length, int self,
                                unsigned long collide) const;
  CameraScene cameraScene(int self) const;
  FloorTexture makeFloorTexture() const;
  CameraScene static_scene;
  bool static_scene_built = false;
  void buildStaticScene();
};

}  // namespace cleaning::sim

#pragma once
// The simulated laboratory (paper sections 1-2): the `sim` executable owns the clock and
// LCM and calls this each physics step (1 ms) and each tick. Only the drive interface
// (wheel commands, tool) moves anything; everything else is read-only measurement.
//
//   World w(loadScenario("config/scenarios/lab.yaml"));
//   int flo = w.robotIndex("flo");
//   w.setWheelCommand(flo, 5.0, 5.0);          // rad/s at each wheel
//   while (w.time() < 1.0) w.step();           // fixed 1 ms steps
//   WheelReading l = w.wheel(flo, Side::Left); // encoders: accumulated angle, rate
//
// Not thread-safe: one thread at a time calls a World (it may be another thread than
// the one that built it). ODE's random state is kept per world, so several worlds may
// live in one process and step alternately.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "sim/world/camera/camera_model.hpp"
#include "sim/world/camera/marker.hpp"
#include "sim/world/litter.hpp"
#include "sim/world/scenario.hpp"
#include "sim/world/types.hpp"

namespace cleaning::sim {

class FloorPlan;

class World {
 public:
  // Builds the world; throws ScenarioError (file, line, key) for a robot placed inside
  // an obstacle or another robot, or litter that cannot be placed.
  explicit World(Scenario scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // ---- time -------------------------------------------------------------------------
  void step();                   // one fixed physics step
  void advance(double seconds);  // whole steps until time() has advanced by `seconds`
  double time() const;           // sim seconds since start
  uint64_t steps() const;
  double stepSize() const;

  // ---- robots and the drive interface ----------------------------------------------
  const Scenario& scenario() const;
  int robotCount() const;
  int robotIndex(std::string_view name) const;  // throws std::out_of_range
  const std::string& robotName(int robot) const;
  RobotKind robotKind(int robot) const;
  const RobotSpec& robotSpec(int robot) const;

  // Wheel angular velocities (rad/s, forward positive) the drives command; a disabled
  // wheel turns freely. Kept until changed.
  void setWheelCommand(int robot, double left_rad_s, double right_rad_s);
  void setWheelEnabled(int robot, bool left, bool right);
  // Flo: brush down (on) / lifted (off: its load is left as a pile). Joh: vacuum on/off.
  void setTool(int robot, bool on);
  // Flo: release the brush's load as a pile (the brush stays as it is). Returns its size.
  int dumpTool(int robot);
  bool toolOn(int robot) const;
  int toolLoad(int robot) const;  // particles in the brush / vacuumed so far
  // Encoders: accumulated wheel angle (rad) and rate (rad/s) relative to the body.
  WheelReading wheel(int robot, Side side) const;

  // ---- sensors (computed when called: call them at the sensor's rate) --------------
  std::vector<WhiskerReading> whiskers(int robot) const;  // empty when it has none
  // What the whiskers really touch, without the scenario's injected faults (truth).
  std::vector<WhiskerReading> trueWhiskers(int robot) const;
  // Injected faults active now (scenario `faults:`), by index into scenario().faults.
  bool faultActive(size_t fault) const;
  std::vector<SonarReading> sonar(int robot);             // draws sonar noise
  double sonarMaxRange(int robot) const;
  BumpReading bump(int robot) const;  // the bumper touched something in the last step
  bool hasCamera(int robot) const;
  const CameraModel& cameraModel(int robot) const;  // throws std::logic_error without one
  // Renders the robot's camera now (grey, model width x height). Call at model fps.
  void renderCamera(int robot, cv::Mat& image);
  // Flo's marker pattern on its top (nullptr for a robot without one).
  const MarkerGeometry* marker(int robot) const;

  // ---- truth and measurements ------------------------------------------------------
  Truth truth() const;
  const std::vector<Particle>& litter() const;
  const std::vector<Pile>& piles() const;
  Metrics metrics() const;
  // Robots thrown or tipped over so far (types.hpp UpsetEvent): a physics defect each.
  const std::vector<UpsetEvent>& upsets() const;
  const std::vector<CollisionEvent>& collisions() const;  // in time order
  // The planar path each robot took (sampled every 0.1 s).
  const std::vector<Pose2>& path(int robot) const;
  // Top-down picture: walls, furniture, doors, people, litter, robots and their paths.
  cv::Mat renderMap(double px_per_m = 60.0) const;
  void writeMap(const std::string& png_path, double px_per_m = 60.0) const;  // throws on failure
  // FNV-1a over every body's state, the wheel encoders, the litter and the counters.
  uint64_t stateHash() const;
  const FloorPlan& floorPlan() const;
  // ODE solver messages so far in this process (the first is printed to stderr).
  static long odeMessages();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace cleaning::sim

#pragma once
// Scenes of the real sim for the vision server's accuracy tests and the calibration
// tool: scenario YAML built in code (Joh and Flo at known poses, obstacles, litter piles
// as clusters of particles, lighting), a World made from it, and its truth in Joh's frame.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/world/world.hpp"
#include "vision_server/sensing/camera_model.hpp"
#include "vision_server/server/calibrator.hpp"

namespace cleaning::vision::simscene {

struct Box {
  double x, y, sx, sy, heading_deg = 0, height = 1.0;
  std::string kind = "cabinets";  // cabinets | equipment | books
};

struct PileSpec {
  double x, y;       // world metres
  int particles = 40;
  double radius = 0.05;
};

struct SceneSpec {
  std::string name = "vision_scene";
  uint64_t seed = 1;
  double room_w = 8, room_h = 8;
  double joh_x = 4, joh_y = 1, joh_heading_deg = 90;
  bool flo = false;
  double flo_x = 4, flo_y = 3, flo_heading_deg = 0;
  std::vector<Box> boxes;
  std::vector<PileSpec> piles;
  std::vector<std::pair<double, double>> lighting;  // (t, brightness) keys; empty: constant 1
};

std::string scenario_yaml(const SceneSpec& s);
std::unique_ptr<sim::World> make_world(const SceneSpec& s);
// config/scenarios/<name>.yaml with only Joh, at `joh` (world metres, degrees), and
// without people, doors and litter: the static laboratory as the free-space truth knows it.
std::unique_ptr<sim::World> lab_world(const std::string& scenario, double x, double y, double heading_deg, uint64_t seed);
// The image of the sim camera of robot `robot` now.
cv::Mat render(sim::World& w, int robot);

// The sim's camera model as the vision server's (same numbers, as published on CAMERA_MODEL_JOH).
CameraModel camera_of(const sim::World& w, int robot);

struct Pose {
  double x, y, heading;
};
// Pose of `other` in the frame of `self` (x ahead, y left).
Pose relative_pose(const sim::World& w, int self, int other);
// A world point in the frame of robot `self`.
Eigen::Vector2d to_robot(const sim::World& w, int self, double x, double y);

// A large bare room (only carpet in view, out to the horizon) for calibration.
SceneSpec bare_carpet_room(uint64_t seed);
// Drives Joh on a slow arc in `scene` and feeds its camera frames (30 Hz) to a
// Calibrator until it is done; returns the calibration. The frames are a pure
// function of the scene and its seed.
// `textures` (if given) receives every cell's texture (texture.hpp) in the sampled frames.
FreeSpaceCalibration calibrate_in_sim(const SceneSpec& scene, const CalibratorConfig& config,
                                      std::vector<float>* textures = nullptr);

}  // namespace cleaning::vision::simscene

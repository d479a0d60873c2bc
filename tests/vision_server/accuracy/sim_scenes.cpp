#include "tests/vision_server/accuracy/sim_scenes.hpp"

#include <cmath>

#include <fmt/format.h>

#include "vision_server/server/texture.hpp"

namespace cleaning::vision::simscene {

std::string scenario_yaml(const SceneSpec& s) {
  std::string y = fmt::format("name: {}\nseed: {}\nfloor: [0, 0, {}, {}]\nwalls:\n", s.name, s.seed, s.room_w, s.room_h);
  y += fmt::format("  - {{from: [0, 0], to: [{0}, 0]}}\n  - {{from: [{0}, 0], to: [{0}, {1}]}}\n", s.room_w, s.room_h);
  y += fmt::format("  - {{from: [{0}, {1}], to: [0, {1}]}}\n  - {{from: [0, {1}], to: [0, 0]}}\n", s.room_w, s.room_h);
  for (const char* kind : {"cabinets", "equipment", "books"}) {
    std::string part;
    for (const Box& b : s.boxes)
      if (b.kind == kind)
        part += fmt::format("  - {{center: [{}, {}], size: [{}, {}], heading_deg: {}, height: {}}}\n", b.x, b.y, b.sx, b.sy,
                            b.heading_deg, b.height);
    if (!part.empty()) y += std::string(kind) + ":\n" + part;
  }
  if (!s.lighting.empty()) {
    y += "lighting:\n  keys: [";
    for (std::size_t i = 0; i < s.lighting.size(); ++i)
      y += fmt::format("{}[{}, {}]", i ? ", " : "", s.lighting[i].first, s.lighting[i].second);
    y += "]\n";
  }
  y += "litter:\n  wall_zone: 0\n  open_floor: 0\n  min_clearance_m: 0\n";
  if (!s.piles.empty()) {
    y += "  points:\n";
    for (std::size_t k = 0; k < s.piles.size(); ++k) {
      const PileSpec& p = s.piles[k];
      // A sunflower spiral fills the disc evenly and deterministically.
      for (int i = 0; i < p.particles; ++i) {
        const double r = p.radius * std::sqrt((i + 0.5) / p.particles);
        const double a = i * 2.39996322972865332 + static_cast<double>(k);
        y += fmt::format("    - [{:.4f}, {:.4f}]\n", p.x + r * std::cos(a), p.y + r * std::sin(a));
      }
    }
  }
  y += "robots:\n";
  y += fmt::format("  - {{name: joh, kind: joh, pose: [{}, {}, {}]}}\n", s.joh_x, s.joh_y, s.joh_heading_deg);
  if (s.flo) y += fmt::format("  - {{name: flo, kind: flo, pose: [{}, {}, {}]}}\n", s.flo_x, s.flo_y, s.flo_heading_deg);
  return y;
}

std::unique_ptr<sim::World> make_world(const SceneSpec& s) {
  sim::Scenario sc = sim::parseScenario(scenario_yaml(s), s.name);
  sc.seed = s.seed;
  return std::make_unique<sim::World>(std::move(sc));
}

std::unique_ptr<sim::World> lab_world(const std::string& scenario, double x, double y, double heading_deg, uint64_t seed) {
  sim::Scenario sc = sim::loadScenario(std::string(CLEANING_SOURCE_DIR) + "/config/scenarios/" + scenario + ".yaml");
  sc.seed = seed;
  sc.people.clear();
  sc.doors.clear();
  sc.litter = sim::LitterSpec{};
  sc.litter.seed = seed;
  sc.lighting = sim::LightingSpec{};
  std::erase_if(sc.robots, [](const sim::RobotSpec& r) { return r.name != "joh"; });
  sc.robots.at(0).pose = {x, y, heading_deg * M_PI / 180};
  return std::make_unique<sim::World>(std::move(sc));
}

cv::Mat render(sim::World& w, int robot) {
  cv::Mat img;
  w.renderCamera(robot, img);
  return img;
}

CameraModel camera_of(const sim::World& w, int robot) {
  const sim::CameraModel& m = w.cameraModel(robot);
  CameraModel c;
  c.width = m.width;
  c.height = m.height;
  c.fx = m.fx, c.fy = m.fy, c.cx = m.cx, c.cy = m.cy, c.k1 = m.k1, c.k2 = m.k2;
  c.height_m = m.height_m;
  c.tilt_rad = m.tilt_rad;
  c.forward_m = m.forward_m;
  return c;
}

Eigen::Vector2d to_robot(const sim::World& w, int self, double x, double y) {
  const sim::Truth t = w.truth();
  const sim::Pose2& p = t.robots[static_cast<std::size_t>(self)].pose;
  const double dx = x - p.x, dy = y - p.y, c = std::cos(p.theta), s = std::sin(p.theta);
  return {c * dx + s * dy, -s * dx + c * dy};
}

Pose relative_pose(const sim::World& w, int self, int other) {
  const sim::Truth t = w.truth();
  const sim::Pose2& a = t.robots[static_cast<std::size_t>(self)].pose;
  const sim::Pose2& b = t.robots[static_cast<std::size_t>(other)].pose;
  const Eigen::Vector2d r = to_robot(w, self, b.x, b.y);
  return {r.x(), r.y(), std::remainder(b.theta - a.theta, 2 * M_PI)};
}

SceneSpec bare_carpet_room(uint64_t seed) {
  SceneSpec s;
  s.name = "bare_carpet";
  s.seed = seed;
  // The camera sees the floor to about 18 m ahead: a room wide enough that no wall is in view.
  s.room_w = s.room_h = 44;
  s.joh_x = s.joh_y = 22;
  s.joh_heading_deg = 0;
  return s;
}

FreeSpaceCalibration calibrate_in_sim(const SceneSpec& scene, const CalibratorConfig& config, std::vector<float>* textures) {
  auto w = make_world(scene);
  const int joh = w->robotIndex("joh");
  const sim::CameraModel& cm = w->cameraModel(joh);
  Calibrator cal(config, cm.width, cm.height);
  w->setWheelCommand(joh, 2.0, 3.0);  // a slow left arc: the carpet under the camera changes
  cv::Mat img;
  const double dt = 1.0 / cm.fps;
  for (int i = 0; !cal.done(); ++i) {
    if (i > 0) w->advance(dt);
    w->renderCamera(joh, img);
    const int before = cal.collected();
    cal.add(GrayView::of(img));
    if (textures && cal.collected() > before) {
      const CarpetGrid grid(config.grid, cm.width, cm.height);
      const cv::Mat1f t = cell_texture(GrayView::of(img), grid.geometry(), config.grid.template_size);
      textures->insert(textures->end(), t.begin(), t.end());
    }
  }
  return cal.finish();
}

}  // namespace cleaning::vision::simscene

#pragma once
// Renders Joh's camera image from a snapshot of the scene, directly in distorted image
// space: the textured floor by one remap (each pixel sees a fixed floor point in the
// robot's frame), litter as dots on it, then vertical prisms (walls, furniture, robots)
// and columns (legs, poles, people) painted far to near with their edges bent by the lens,
// then vignetting, lighting brightness and sensor noise. Pure OpenCV, no physics.
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/world/camera/camera_model.hpp"

namespace cleaning::sim {

// The floor's appearance over the whole room: texture pixel (col, row) is the floor
// point (x0 + col / px_per_m, y0 + row / px_per_m).
struct FloorTexture {
  cv::Mat image;  // CV_8U
  double x0 = 0, y0 = 0, px_per_m = 200;
};

// A vertical prism standing on a convex footprint (counter-clockwise, world metres).
struct ScenePrism {
  std::vector<cv::Point2d> footprint;
  double z0 = 0, z1 = 1;
  uint8_t shade = 128;
  uint32_t hidden_sides = 0;  // bit i: side i (footprint[i] -> [i+1]) is never seen
  // Optional texture on the top face: texture corners (0,0), (w,0), (w,h), (0,h) sit at
  // these four world points.
  const cv::Mat* top_texture = nullptr;
  std::array<cv::Point2d, 4> top_texture_corners{};
};

// A vertical cylinder (leg, pole, person), drawn as a quad facing the camera.
struct SceneColumn {
  double x = 0, y = 0, radius = 0.02, z0 = 0, z1 = 1;
  uint8_t shade = 80;
};

// Something flat on the floor (a litter particle).
struct SceneDot {
  double x = 0, y = 0, radius = 0.01;
  uint8_t shade = 230;
};

struct CameraScene {
  std::vector<ScenePrism> prisms;
  std::vector<SceneColumn> columns;
  std::vector<SceneDot> dots;
};

class CameraRenderer {
 public:
  CameraRenderer(const CameraModel& model, FloorTexture floor, uint64_t noise_seed);

  // The image seen by a camera on a robot at (x, y, theta) in the world, with the lighting
  // brightness (1 = nominal). `out` becomes model().height x model().width, CV_8U.
  void render(const CameraScene& scene, double x, double y, double theta, double brightness,
              cv::Mat& out) {
    render(std::vector<const CameraScene*>{&scene}, x, y, theta, brightness, out);
  }
  // The same for a scene in parts (e.g. a static part built once and a per-frame part).
  void render(const std::vector<const CameraScene*>& parts, double x, double y, double theta, double brightness,
              cv::Mat& out);

  const CameraModel& model() const { return model_; }
  // The last frame before vignetting, lighting and noise (for tests and looking at).
  const cv::Mat& scene() const { return frame_; }

 private:
  struct Face;
  // Camera-frame point -> distorted pixel. Beyond the lens' useful field the distortion
  // is continued linearly so that polygons reaching far off-screen keep their shape.
  cv::Point2d project(const cv::Vec3d& pc) const;
  void drawFloor(double x, double y, double theta);
  void collectPrism(const ScenePrism& p, const cv::Matx33d& R_wc, const cv::Vec3d& C,
                    std::vector<Face>& faces) const;
  void drawFace(const Face& f, const cv::Matx33d& R_wc, const cv::Vec3d& C);
  void drawDot(double u, double v, double r, uint8_t shade);

  CameraModel model_;
  FloorTexture floor_;
  double r_lin_ = 0, rd_lin_ = 0, slope_lin_ = 0;  // linear continuation of the distortion
  cv::Mat floor_a_, floor_b_;  // per pixel: the floor point it sees, robot frame (CV_32F)
  cv::Mat floor_u_, floor_v_;  // per frame: texture coordinates
  cv::Mat frame_;
  std::vector<uint16_t> gain_;  // vignetting per output pixel, 8.8 fixed point
  std::vector<int8_t> noise_;  // a bank of Gaussian noise, read at a random offset
  cv::RNG rng_;
};

}  // namespace cleaning::sim

#pragma once
// Synthetic camera images for the vision tests: a carpet-textured floor seen through the
// camera model (perspective, radial distortion, vignetting, sensor noise), litter piles
// on it, obstacles, and Flo's marker rendered by ray casting.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision_server/sensing/camera_model.hpp"
#include "vision_server/sensing/marker_model.hpp"

namespace cleaning::vision::synth {

// The camera the synthetic tests look through: Joh's, 0.6 m up, tilted 0.5 rad down.
CameraModel joh_camera();


// A floor texture: texel (col, row) covers floor x = x0 + col*texel_m, y = y0 + row*texel_m.
struct Floor {
  cv::Mat1f texture;
  double texel_m = 0.005;
  double x0 = -1, y0 = -4;
};

// Carpet: smoothed noise, mean grey `mean`, standard deviation about `contrast`.
Floor make_carpet(double size_m, double texel_m, unsigned seed, double mean = 120, double contrast = 30);
// A pile of litter: a disc of speckle with mean `grey` at a floor position.
void draw_pile(Floor& floor, const Eigen::Vector2d& at, double radius_m, double grey, unsigned seed);

struct Shot {
  double gain = 1.0;          // global lighting
  double vignetting = 0.4;    // brightness falls by this much at the image corners
  double edge_blur = 0.8;     // the lens softens the image towards the corners (blend weight there)
  double noise = 2.0;         // sensor noise, grey levels
  unsigned seed = 1;
  Eigen::Vector2d robot_offset{0, 0};  // the floor moves by this under the robot (another place on the carpet)
};

class Renderer {
 public:
  explicit Renderer(const CameraModel& camera, int supersample = 2);

  // The floor as the camera sees it (float, before lighting and noise).
  cv::Mat1f floor(const Floor& f, const Eigen::Vector2d& robot_offset = {0, 0}) const;
  // Flo's marker (a white board with the black rectangle) over an image, Flo at
  // (x, y, heading) in the robot frame.
  void marker(cv::Mat1f& img, const MarkerModel& m, double x, double y, double heading, double board_margin_m = 0.05) const;
  // Lighting, vignetting, noise, quantisation.
  cv::Mat1b finish(const cv::Mat1f& img, const Shot& shot) const;

  const CameraModel& camera() const { return camera_; }

 private:
  CameraModel camera_;
  int ss_;
  std::vector<Eigen::Vector3f> rays_;  // per sub-pixel, robot frame
};

}  // namespace cleaning::vision::synth

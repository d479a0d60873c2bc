#pragma once
// The network of Kalman filters that tracks the marker's ten templates ([Heinzmann 97]).
// Each template has a constant-velocity filter of its image position. Every frame:
//  1. each filter predicts and its template is searched around that, as far as the
//     prediction's uncertainty reaches (gate_sigmas, between search_radius and max_search_radius);
//  2. the match updates the filter, with a covariance taken from the valley of the SAD
//     surface around its minimum (a template on a straight side is sure across the side
//     and unsure along it), unless the match is gated out (occlusion, mismatch);
//  3. the other nine predict each template's position from the marker's shape (a
//     homography from the model plane, fitted to them, weighted by their certainty),
//     and that prediction updates its filter too.
// Scale, rotation and lighting: templates are magnified to keep their footprint on the
// marker about patch_m wide, re-captured at the network's estimate when the marker's
// local scale or rotation has drifted from the capture's, and scaled by the change of
// the marker's brightness since capture.
#include <vector>

#include <Eigen/Core>

#include "vision_server/matcher/engine.hpp"

namespace cleaning::vision {

struct NetworkConfig {
  int template_size = 8;
  int search_radius = 8;               // least search, +-px around the prediction
  int max_search_radius = 24;          // most: the window grows with the prediction's uncertainty (gate_sigmas)
  double initial_velocity_px = 10.0;   // std of the image velocity at the start (px per frame): the camera
                                       // robot's fastest turn moves the marker this fast
  double patch_m = 0.05;               // wanted template footprint on the marker (model units)
  double process_noise_px = 1.0;       // acceleration noise per frame
  double match_floor_px = 0.5;         // least standard deviation of a match
  double sad_noise = 2.0;              // grey levels per pixel: SAD within this of the minimum is "as good"
  double network_sigma_px = 1.0;       // shape model error of a prediction from the others
  double gate_sigmas = 4.0;            // matches further than this from the prediction are rejected
  double max_sad_per_pixel = 45.0;     // matches worse than this are rejected
  double refresh_rotation_rad = 0.15;  // re-capture a template after this much rotation ...
  double refresh_scale = 0.2;          // ... or this relative change of scale
  double refresh_max_innovation_px = 1.5;
  double confident_px = 3.0;           // a template is usable for the pose below this std
};

struct TrackedPoint {
  Eigen::Vector2d position{0, 0};          // fused estimate, image pixels
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
  Eigen::Vector2d velocity{0, 0};
  bool matched = false;                    // its own match was accepted this frame
  Eigen::Vector2d match{0, 0};             // the match (sub-pixel), if any
  double sad_per_pixel = 0;
  int magnification = 1;
  int captures = 0;                        // how often its template was (re)captured
};

class TemplateNetwork {
 public:
  // model: the points in the marker plane; config checked (pal::Error).
  TemplateNetwork(std::vector<Eigen::Vector2d> model, const NetworkConfig& config = {}, Isa isa = best_isa());

  // Starts tracking with the points' image positions in this frame.
  void initialise(const GrayView& frame, const std::vector<Eigen::Vector2d>& image_points);
  // One frame. Returns the number of accepted matches.
  int update(const GrayView& frame);

  const std::vector<TrackedPoint>& points() const { return pts_; }
  bool initialised() const { return initialised_; }
  int matched() const;
  // Model plane to image, fitted to all points by their certainty.
  Eigen::Matrix3d homography() const;
  double light_level() const { return light_; }
  const NetworkConfig& config() const { return config_; }

 private:
  struct Filter {
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  };
  struct Capture {
    std::vector<std::uint8_t> base;  // pixels as captured
    double base_mean = 0;
    double light = 1;                // light level at capture
    Eigen::Vector2d offset{0, 0};    // point minus footprint centre at capture
    double scale = 1, rotation = 0;  // local marker scale (px per model unit) and rotation at capture
  };
  void capture(int i, const GrayView& frame, const Eigen::Vector2d& at);
  void local_affine(int i, const Eigen::Matrix3d& h, double& scale, double& rotation) const;
  int wanted_magnification(double scale) const;
  Eigen::Vector2d footprint_centre_offset(int i) const;
  void kalman_update(Filter& f, const Eigen::Vector2d& z, const Eigen::Matrix2d& r);
  void sync_points();

  std::vector<Eigen::Vector2d> model_;
  NetworkConfig config_;
  TemplateMatcher matcher_;
  std::vector<int> ids_;
  std::vector<Filter> filters_;
  std::vector<Capture> captures_;
  std::vector<TrackedPoint> pts_;
  double light_ = 1;          // of the templates in the matcher
  double pending_light_ = 1;  // measured at the last frame's matches
  bool initialised_ = false;
};

// Weighted least-squares homography from model points to image points (normalised DLT).
// Needs at least 4 points with positive weight; returns false if degenerate.
bool fit_homography(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                    const std::vector<double>& weights, Eigen::Matrix3d& h);
Eigen::Vector2d apply_homography(const Eigen::Matrix3d& h, const Eigen::Vector2d& p);

}  // namespace cleaning::vision

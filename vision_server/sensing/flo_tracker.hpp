#pragma once
// Tracking Flo (section 2.2, Visual Servoing): the template network on Flo's marker,
// and Flo's position and heading relative to Joh from the projective transformation
// between the marker's plane and the image (cv::solvePnP, IPPE for a planar target,
// with the camera's intrinsics and distortion) using every template the network is
// sure of (at least four), then the camera's extrinsics and the marker's mounting.
#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vision_server/sensing/camera_model.hpp"
#include "vision_server/sensing/marker_model.hpp"
#include "vision_server/sensing/template_network.hpp"

namespace cleaning::vision {

struct FloPose {
  bool valid = false;
  int n_used = 0;                 // templates used for the pose
  int n_matched = 0;              // templates with an accepted match this frame
  double x = 0, y = 0;            // Flo's centre, Joh's frame (x ahead, y left), metres
  double heading = 0;             // Flo's heading relative to Joh's, radians
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // of (x, y, heading), from the templates' covariances
  double reprojection_rms_px = 0;
};

class FloTracker {
 public:
  FloTracker(const CameraModel& camera, const MarkerModel& marker, const NetworkConfig& config = {}, Isa isa = best_isa());

  // Where the marker's points appear for a Flo pose (x, y, heading) in Joh's frame.
  std::array<std::optional<Eigen::Vector2d>, MarkerModel::kPoints> expected_points(double x, double y, double heading) const;
  // Starts tracking from a pose guess (e.g. from the announced position) or from image points.
  // Throws pal::Error if a point is outside the image.
  void initialise(const GrayView& frame, double x, double y, double heading);
  void initialise(const GrayView& frame, const std::vector<Eigen::Vector2d>& image_points);
  FloPose update(const GrayView& frame);

  // The pose from image points of the marker's points; use[i] selects them (>= 4).
  FloPose pose_from_points(const std::vector<Eigen::Vector2d>& image_points, const std::vector<Eigen::Matrix2d>& covs,
                           const std::vector<bool>& use) const;

  const TemplateNetwork& network() const { return network_; }
  const CameraModel& camera() const { return camera_; }
  const MarkerModel& marker() const { return marker_; }

 private:
  bool solve(const std::vector<Eigen::Vector2d>& pts, const std::vector<bool>& use, Eigen::Vector3d& xyh, double* rms) const;

  CameraModel camera_;
  MarkerModel marker_;
  TemplateNetwork network_;
};

}  // namespace cleaning::vision

#pragma once
// Flo's marker as the lab's Flo carries it: a rectangle painted flat on Flo's top (the
// sim's MarkerGeometry), length_m along Flo's x, width_m across, height_m above the
// floor. (The sensing library's MarkerModel is a vertical board; this one lies in the
// plane z = height_m, so the projective transformation is the one between that plane
// and the image, which the camera model gives: with the plane's height known, Flo's pose
// has three unknowns, x, y and heading, fitted to at least four tracked points.)
#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vision_server/sensing/camera_model.hpp"

namespace pal {
class Params;
}

namespace cleaning::vision {

struct TopMarker {
  static constexpr int kPoints = 10;
  double length_m = 0.36;
  double width_m = 0.30;
  double height_m = 0.33;

  static TopMarker from_params(pal::Params& p, const std::string& prefix = "marker");
  // In Flo's frame (x ahead, y left): the four corners (front-left, front-right,
  // rear-right, rear-left), the left side at +-1/3, the right side at +-1/3, the front
  // and rear middles (the sim's feature order).
  std::array<Eigen::Vector2d, kPoints> points() const;
  std::array<Eigen::Vector2d, 4> corners() const;
};

struct PlanarPose {
  double x = 0, y = 0, heading = 0;  // Flo in Joh's frame
};

// A point of Flo's frame in Joh's, for Flo at `pose`.
Eigen::Vector2d in_joh_frame(const PlanarPose& pose, const Eigen::Vector2d& flo_point);

struct MarkerPoseFit {
  bool valid = false;
  PlanarPose pose;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double rms_px = 0;
  int used = 0;
};

class MarkerGeometry {
 public:
  MarkerGeometry(const CameraModel& camera, const TopMarker& marker) : camera_(camera), marker_(marker) {}

  // Where a point of Flo's frame at the marker's height appears for a pose.
  std::optional<Eigen::Vector2d> project(const PlanarPose& pose, const Eigen::Vector2d& flo_point) const;
  std::array<std::optional<Eigen::Vector2d>, TopMarker::kPoints> expected_points(const PlanarPose& pose) const;
  // The point of the marker's plane (Joh's frame) a pixel sees; nullopt above it.
  std::optional<Eigen::Vector2d> to_plane(const Eigen::Vector2d& px) const;
  // Pose from image points of the model points `model` (Flo's frame); use[i] selects
  // them (>= 3 needed, 4 for a check). Gauss-Newton on the reprojection error weighted
  // by each point's covariance, started from a rigid fit on the plane.
  MarkerPoseFit fit(const std::vector<Eigen::Vector2d>& model, const std::vector<Eigen::Vector2d>& image,
                    const std::vector<Eigen::Matrix2d>& covs, const std::vector<bool>& use) const;

  const CameraModel& camera() const { return camera_; }
  const TopMarker& marker() const { return marker_; }

 private:
  CameraModel camera_;
  TopMarker marker_;
};

// Weighted rigid 2-D fit (rotation + translation) taking `from` onto `to`.
PlanarPose rigid_fit(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                     const std::vector<double>& w);

}  // namespace cleaning::vision

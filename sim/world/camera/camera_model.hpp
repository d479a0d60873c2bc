#pragma once
// Joh's camera as a pinhole with radial distortion, mounted on the robot at a height and
// tilted down. The same numbers are published for the vision server's image-to-floor
// transform, so everything here is a pure function of the model.
#include <Eigen/Core>
#include <optional>

namespace cleaning::sim {

struct CameraModel {
  int width = 320;
  int height = 240;
  double fx = 290.0, fy = 290.0;   // pixels
  double cx = 159.5, cy = 119.5;   // pixels
  double k1 = -0.18, k2 = 0.03;    // radial distortion (OpenCV convention)
  double forward_m = 0.12;         // lens ahead of the robot centre
  double height_m = 0.80;          // lens above the floor
  double tilt_rad = 0.4363;        // optical axis down from horizontal (25 deg)
  double fps = 30.0;
  double vignetting = 0.35;        // relative brightness loss at the image corner
  double noise_sd = 2.0;           // grey levels

  // Camera axes (OpenCV: x right, y down, z forward) expressed in the robot frame
  // (x forward, y left, z up); rows are the camera axes.
  Eigen::Matrix3d robotToCameraRotation() const;
  Eigen::Vector3d lensInRobot() const { return {forward_m, 0.0, height_m}; }

  // Normalised (undistorted) image coordinates -> distorted normalised coordinates.
  Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xn) const;
  // Inverse of distortNormalized by fixed-point iteration (converges for |k| as used).
  Eigen::Vector2d undistortNormalized(const Eigen::Vector2d& xd) const;

  // A point in the robot frame -> distorted pixel, or nothing when behind the lens.
  std::optional<Eigen::Vector2d> projectRobotPoint(const Eigen::Vector3d& p_robot) const;
  // A distorted pixel -> the floor point (z = 0) it sees, in the robot frame, or nothing
  // when the pixel looks above the horizon.
  std::optional<Eigen::Vector2d> pixelToFloor(double u, double v) const;
};

}  // namespace cleaning::sim

#pragma once
// Joh's camera: a pinhole with radial distortion (k1, k2), mounted height_m above the
// floor and forward_m ahead of the robot's centre, looking ahead and tilted down by
// tilt_rad. Robot frame: origin on the floor under the robot's centre, x ahead, y left,
// z up. Camera frame (OpenCV): x right, y down, z along the optical axis.
// Fields match lcmtypes/camera_model_t.lcm.
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace pal {
class Params;
}

namespace cleaning::vision {

struct CameraModel {
  int width = 320;
  int height = 240;
  double fx = 300, fy = 300, cx = 159.5, cy = 119.5;
  double k1 = 0, k2 = 0;
  double height_m = 0.6;
  double tilt_rad = 0.5;
  double forward_m = 0.0;

  // Reads keys prefix.width, prefix.fx, ... (all required). Throws pal::Error naming
  // the file, line and key of a missing or bad value.
  static CameraModel from_params(pal::Params& p, const std::string& prefix = "camera");
  static CameraModel load(const std::string& yaml_path);
  std::string to_yaml(const std::string& prefix = "camera") const;
  void validate(const std::string& where) const;

  // Normalised (undistorted) image coordinates <-> distorted ones.
  Eigen::Vector2d distort(const Eigen::Vector2d& n) const;
  Eigen::Vector2d undistort(const Eigen::Vector2d& d) const;  // Newton iterations
  Eigen::Vector2d pixel_to_normalised(const Eigen::Vector2d& px) const;
  Eigen::Vector2d normalised_to_pixel(const Eigen::Vector2d& n) const;

  // Extrinsics: rotation from camera to robot frame, and the lens position (robot frame).
  Eigen::Matrix3d robot_from_camera() const;
  Eigen::Vector3d lens_position() const { return {forward_m, 0.0, height_m}; }

  // A robot-frame point to a pixel; nullopt if it is behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_robot) const;
  // Unit ray of a pixel, robot frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& px) const;
  // Pixel <-> floor point (x ahead, y left, metres). image_to_floor is nullopt at or above the horizon.
  std::optional<Eigen::Vector2d> image_to_floor(const Eigen::Vector2d& px) const;
  std::optional<Eigen::Vector2d> floor_to_image(const Eigen::Vector2d& floor) const;

  cv::Matx33d camera_matrix() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  cv::Mat distortion() const { return (cv::Mat_<double>(1, 4) << k1, k2, 0.0, 0.0); }
};

}  // namespace cleaning::vision

#pragma once
// Flo's marker (Figure 6a): a rectangle width_m x height_m, vertical, mounted on Flo
// with its centre at (mount_x, mount_y, mount_z) of Flo's body frame (x ahead, y left,
// z up) and its face looking along face_yaw (pi: the marker is on Flo's back). Marker
// plane coordinates: u to the right and v down as seen facing it, from the centre, in
// metres. The ten tracked points are its corners and points on its sides.
#include <array>
#include <string>

#include <Eigen/Core>

namespace pal {
class Params;
}

namespace cleaning::vision {

struct MarkerModel {
  static constexpr int kPoints = 10;
  double width_m = 0.30;
  double height_m = 0.20;
  double mount_x = -0.15, mount_y = 0.0, mount_z = 0.30;
  double face_yaw = 3.14159265358979323846;

  static MarkerModel from_params(pal::Params& p, const std::string& prefix = "marker");
  void validate(const std::string& where) const;

  // Corners (top-left, top-right, bottom-right, bottom-left), then the top side at 1/3
  // and 2/3, the right side's middle, the bottom side at 2/3 and 1/3, the left side's middle.
  std::array<Eigen::Vector2d, kPoints> points() const;
  // Marker plane to Flo's body frame: p_flo = rotation * (u, v, 0) + translation.
  Eigen::Matrix3d flo_from_marker_rotation() const;
  Eigen::Vector3d flo_from_marker_translation() const { return {mount_x, mount_y, mount_z}; }
  Eigen::Vector3d point_in_flo(const Eigen::Vector2d& uv) const;
};

}  // namespace cleaning::vision

#include "vision_server/sensing/marker_model.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "pal/core/error.hpp"
#include "pal/core/params.hpp"

namespace cleaning::vision {

MarkerModel MarkerModel::from_params(pal::Params& p, const std::string& prefix) {
  MarkerModel m;
  const std::string k = prefix + ".";
  m.width_m = p.require<double>(k + "width_m");
  m.height_m = p.require<double>(k + "height_m");
  m.mount_x = p.require<double>(k + "mount_x");
  m.mount_y = p.require<double>(k + "mount_y");
  m.mount_z = p.require<double>(k + "mount_z");
  m.face_yaw = p.require<double>(k + "face_yaw");
  m.validate(p.where(prefix));
  return m;
}

void MarkerModel::validate(const std::string& where) const {
  if (!(width_m > 0) || !(height_m > 0))
    throw pal::Error("{}: marker width_m and height_m must be positive, got {} x {}", where, width_m, height_m);
}

std::array<Eigen::Vector2d, MarkerModel::kPoints> MarkerModel::points() const {
  const double w = width_m / 2, h = height_m / 2;
  return {Eigen::Vector2d(-w, -h), {w, -h}, {w, h}, {-w, h},
          {-w / 3, -h}, {w / 3, -h}, {w, 0}, {w / 3, h}, {-w / 3, h}, {-w, 0}};
}

Eigen::Matrix3d MarkerModel::flo_from_marker_rotation() const {
  const Eigen::Vector3d face(std::cos(face_yaw), std::sin(face_yaw), 0);  // towards the viewer
  const Eigen::Vector3d v(0, 0, -1);                                     // down
  const Eigen::Vector3d u = face.cross(v);                               // the viewer's right
  Eigen::Matrix3d r;
  r.col(0) = u;
  r.col(1) = v;
  r.col(2) = u.cross(v);  // into the face
  return r;
}

Eigen::Vector3d MarkerModel::point_in_flo(const Eigen::Vector2d& uv) const {
  return flo_from_marker_rotation() * Eigen::Vector3d(uv.x(), uv.y(), 0) + flo_from_marker_translation();
}

}  // namespace cleaning::vision

#include "vision_server/sensing/camera_model.hpp"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "pal/core/error.hpp"
#include "pal/core/params.hpp"

namespace cleaning::vision {

CameraModel CameraModel::from_params(pal::Params& p, const std::string& prefix) {
  CameraModel c;
  const std::string k = prefix + ".";
  c.width = p.require<int>(k + "width");
  c.height = p.require<int>(k + "height");
  c.fx = p.require<double>(k + "fx");
  c.fy = p.require<double>(k + "fy");
  c.cx = p.require<double>(k + "cx");
  c.cy = p.require<double>(k + "cy");
  c.k1 = p.require<double>(k + "k1");
  c.k2 = p.require<double>(k + "k2");
  c.height_m = p.require<double>(k + "height_m");
  c.tilt_rad = p.require<double>(k + "tilt_rad");
  c.forward_m = p.require<double>(k + "forward_m");
  c.validate(p.where(prefix));
  return c;
}

CameraModel CameraModel::load(const std::string& yaml_path) {
  pal::Params p = pal::Params::load(yaml_path);
  CameraModel c = from_params(p);
  p.finish();
  return c;
}

std::string CameraModel::to_yaml(const std::string& prefix) const {
  return fmt::format(
      "{}:\n  width: {}\n  height: {}\n  fx: {}\n  fy: {}\n  cx: {}\n  cy: {}\n  k1: {}\n  k2: {}\n"
      "  height_m: {}\n  tilt_rad: {}\n  forward_m: {}\n",
      prefix, width, height, fx, fy, cx, cy, k1, k2, height_m, tilt_rad, forward_m);
}

void CameraModel::validate(const std::string& where) const {
  if (width <= 0 || height <= 0) throw pal::Error("{}: camera size must be positive, got {}x{}", where, width, height);
  if (!(fx > 0) || !(fy > 0)) throw pal::Error("{}: camera fx, fy must be positive, got {}, {}", where, fx, fy);
  if (!(height_m > 0)) throw pal::Error("{}: camera height_m must be above the floor, got {}", where, height_m);
  if (!(std::abs(tilt_rad) < M_PI / 2)) throw pal::Error("{}: camera tilt_rad must be within +-pi/2, got {}", where, tilt_rad);
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& n) const {
  const double r2 = n.squaredNorm();
  return n * (1.0 + k1 * r2 + k2 * r2 * r2);
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& d) const {
  // Solve r_d = r (1 + k1 r^2 + k2 r^4) for r by Newton's method; the direction is kept.
  const double rd = d.norm();
  if (rd == 0.0 || (k1 == 0.0 && k2 == 0.0)) return d;
  double r = rd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = r * r;
    const double f = r * (1 + k1 * r2 + k2 * r2 * r2) - rd;
    const double df = 1 + 3 * k1 * r2 + 5 * k2 * r2 * r2;
    if (df <= 1e-9) break;  // past the distortion's fold: keep the last good radius
    const double step = f / df;
    r -= step;
    if (std::abs(step) < 1e-12) break;
  }
  return d * (r / rd);
}

Eigen::Vector2d CameraModel::pixel_to_normalised(const Eigen::Vector2d& px) const {
  return undistort({(px.x() - cx) / fx, (px.y() - cy) / fy});
}

Eigen::Vector2d CameraModel::normalised_to_pixel(const Eigen::Vector2d& n) const {
  const Eigen::Vector2d d = distort(n);
  return {fx * d.x() + cx, fy * d.y() + cy};
}

Eigen::Matrix3d CameraModel::robot_from_camera() const {
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);   // camera x: right
  r.col(1) = Eigen::Vector3d(-s, 0, -c);  // camera y: down (tilted)
  r.col(2) = Eigen::Vector3d(c, 0, -s);   // optical axis: ahead, tilted down
  return r;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_robot) const {
  const Eigen::Vector3d pc = robot_from_camera().transpose() * (p_robot - lens_position());
  if (pc.z() <= 1e-9) return std::nullopt;
  return normalised_to_pixel({pc.x() / pc.z(), pc.y() / pc.z()});
}

Eigen::Vector3d CameraModel::ray(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d n = pixel_to_normalised(px);
  return (robot_from_camera() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
}

std::optional<Eigen::Vector2d> CameraModel::image_to_floor(const Eigen::Vector2d& px) const {
  const Eigen::Vector3d d = ray(px);
  if (d.z() >= -1e-9) return std::nullopt;
  const double t = -height_m / d.z();
  const Eigen::Vector3d p = lens_position() + t * d;
  return Eigen::Vector2d(p.x(), p.y());
}

std::optional<Eigen::Vector2d> CameraModel::floor_to_image(const Eigen::Vector2d& floor) const {
  return project({floor.x(), floor.y(), 0.0});
}

}  // namespace cleaning::vision

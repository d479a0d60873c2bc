#include "sim/world/camera/camera_model.hpp"

#include <cmath>

namespace cleaning::sim {

Eigen::Matrix3d CameraModel::robotToCameraRotation() const {
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  const Eigen::Vector3d f(1, 0, 0), l(0, 1, 0), u(0, 0, 1);
  Eigen::Matrix3d r;
  r.row(0) = (-l).transpose();              // x: right
  r.row(1) = (-s * f - c * u).transpose();  // y: down, tilted with the axis
  r.row(2) = (c * f - s * u).transpose();   // z: forward, tilted down
  return r;
}

Eigen::Vector2d CameraModel::distortNormalized(const Eigen::Vector2d& xn) const {
  const double r2 = xn.squaredNorm();
  return xn * (1.0 + k1 * r2 + k2 * r2 * r2);
}

Eigen::Vector2d CameraModel::undistortNormalized(const Eigen::Vector2d& xd) const {
  Eigen::Vector2d x = xd;
  for (int i = 0; i < 30; ++i) {
    const double r2 = x.squaredNorm();
    x = xd / (1.0 + k1 * r2 + k2 * r2 * r2);
  }
  return x;
}

std::optional<Eigen::Vector2d> CameraModel::projectRobotPoint(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d pc = robotToCameraRotation() * (p - lensInRobot());
  if (pc.z() <= 1e-6) return std::nullopt;
  const Eigen::Vector2d xd = distortNormalized({pc.x() / pc.z(), pc.y() / pc.z()});
  return Eigen::Vector2d(fx * xd.x() + cx, fy * xd.y() + cy);
}

std::optional<Eigen::Vector2d> CameraModel::pixelToFloor(double u, double v) const {
  const Eigen::Vector2d xn = undistortNormalized({(u - cx) / fx, (v - cy) / fy});
  const Eigen::Vector3d ray_robot = robotToCameraRotation().transpose() * Eigen::Vector3d(xn.x(), xn.y(), 1.0);
  if (ray_robot.z() >= -1e-9) return std::nullopt;
  const double t = height_m / -ray_robot.z();
  const Eigen::Vector3d p = lensInRobot() + t * ray_robot;
  return Eigen::Vector2d(p.x(), p.y());
}

}  // namespace cleaning::sim

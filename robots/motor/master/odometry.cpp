#include "robots/motor/master/odometry.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace motor::master {

DiffDriveOdometry::DiffDriveOdometry(double wheel_base, double variance_per_metre)
    : base_(wheel_base), k_(variance_per_metre) {
  if (!(wheel_base > 0)) throw std::invalid_argument(fmt::format("odometry: wheel_base {} must be > 0", wheel_base));
  if (!(variance_per_metre >= 0))
    throw std::invalid_argument(fmt::format("odometry: variance_per_metre {} must be >= 0", variance_per_metre));
}

void DiffDriveOdometry::reset(const Pose2& pose, const Eigen::Matrix3d& covariance) {
  pose_ = pose;
  cov_ = covariance;
  distance_ = 0.0;
}

void DiffDriveOdometry::update(double left, double right) {
  const double ds = 0.5 * (left + right);
  const double dtheta = (right - left) / base_;
  const double mid = pose_.theta + 0.5 * dtheta;
  const double c = std::cos(mid), s = std::sin(mid);

  // Jacobians of the midpoint step with respect to the pose and to (left, right).
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -ds * s;
  F(1, 2) = ds * c;
  Eigen::Matrix<double, 3, 2> G;
  G(0, 0) = 0.5 * c + ds / (2 * base_) * s;
  G(0, 1) = 0.5 * c - ds / (2 * base_) * s;
  G(1, 0) = 0.5 * s - ds / (2 * base_) * c;
  G(1, 1) = 0.5 * s + ds / (2 * base_) * c;
  G(2, 0) = -1.0 / base_;
  G(2, 1) = 1.0 / base_;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = k_ * std::abs(left);
  Q(1, 1) = k_ * std::abs(right);
  cov_ = F * cov_ * F.transpose() + G * Q * G.transpose();

  pose_.x += ds * c;
  pose_.y += ds * s;
  pose_.theta = std::remainder(pose_.theta + dtheta, 2 * std::numbers::pi);
  distance_ += std::abs(ds);
}

}  // namespace motor::master

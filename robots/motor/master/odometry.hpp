#pragma once
// Differential-drive odometry from wheel travel: midpoint integration of the pose and a
// first-order propagation of its covariance, with each wheel's travel error variance
// proportional to the distance it rolled (so the covariance grows with distance).
#include <Eigen/Core>

namespace motor::master {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // rad, wrapped to (-pi, pi]
};

class DiffDriveOdometry {
 public:
  DiffDriveOdometry(double wheel_base, double variance_per_metre);

  void reset(const Pose2& pose = {}, const Eigen::Matrix3d& covariance = Eigen::Matrix3d::Zero());
  // Travel of each wheel's contact point since the last call, in metres.
  void update(double left, double right);

  const Pose2& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return cov_; }
  double distance() const { return distance_; }  // path length of the base centre

 private:
  double base_;
  double k_;
  Pose2 pose_;
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Zero();
  double distance_ = 0.0;
};

}  // namespace motor::master

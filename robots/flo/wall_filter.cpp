#include "robots/flo/wall_filter.hpp"

#include <cmath>

namespace flo {

void WallFilter::predict(double v, double w, double dt) {
  if (!valid_ || dt <= 0) return;
  const double s = std::sin(x_(1)), c = std::cos(x_(1));
  x_(0) -= v * s * dt;
  x_(1) += w * dt;
  Mat F;
  F << 1, -v * c * dt, 0, 1;
  // Process noise: a floor of model error plus odometry error growing with the motion.
  Mat Q = Mat::Zero();
  const double dv = cfg_.q_odo * v * dt, dw = cfg_.q_odo * w * dt;
  Q(0, 0) = cfg_.q_d * dt + dv * dv * s * s;
  Q(1, 1) = cfg_.q_psi * dt + dw * dw;
  P_ = F * P_ * F.transpose() + Q;
}

double WallFilter::expected(double mount_x) const {
  const double s = std::sin(x_(1)), c = std::cos(x_(1));
  return (x_(0) - mount_x * s - cfg_.mount_y * c) / c;
}

bool WallFilter::update_whisker(double mount_x, double distance_m) {
  const double s = std::sin(x_(1)), c = std::cos(x_(1));
  const double y = distance_m - expected(mount_x);
  // dh/dd = 1/c; dh/dpsi = d s / c^2 - x / c^2 (the y_m terms cancel).
  Eigen::RowVector2d H(1.0 / c, (x_(0) * s - mount_x) / (c * c));
  const double S = (H * P_ * H.transpose())(0, 0) + cfg_.r_whisker;
  if (y * y / S > cfg_.gate) return false;
  const Vec K = P_ * H.transpose() / S;
  x_ += K * y;
  P_ = (Mat::Identity() - K * H) * P_;
  P_ = 0.5 * (P_ + P_.transpose());
  return true;
}

WallFilter::Vec WallFilter::from_whiskers(double front_m, double rear_m, const WallFilterConfig& cfg) {
  // d_f - d_r = -(x_f - x_r) tan psi; d = cos psi * (mid + y_m) at the mid point x_mid.
  const double psi = std::atan((rear_m - front_m) / (cfg.front_x - cfg.rear_x));
  const double xm = 0.5 * (cfg.front_x + cfg.rear_x);
  const double mid = 0.5 * (front_m + rear_m);
  const double d = std::cos(psi) * (mid + cfg.mount_y) + xm * std::sin(psi);
  return Vec(d, psi);
}

void WallFilter::update(bool front_touch, double front_m, bool rear_touch, double rear_m) {
  if (!valid_) {
    if (!(front_touch && rear_touch)) return;
    x_ = from_whiskers(front_m, rear_m, cfg_);
    P_ = Mat::Zero();
    P_(0, 0) = cfg_.init_sd_d * cfg_.init_sd_d;
    P_(1, 1) = cfg_.init_sd_psi * cfg_.init_sd_psi;
    valid_ = true;
    rejected_ = 0;
  }
  bool ok_f = !front_touch || update_whisker(cfg_.front_x, front_m);
  bool ok_r = !rear_touch || update_whisker(cfg_.rear_x, rear_m);
  // Both rejected for a while: the wall changed (a corner, a door frame): start again from
  // the whiskers.
  rejected_ = front_touch && rear_touch && !ok_f && !ok_r ? rejected_ + 1 : 0;
  if (rejected_ >= cfg_.restart_after) {
    valid_ = false;
    update(front_touch, front_m, rear_touch, rear_m);
  }
}

}  // namespace flo

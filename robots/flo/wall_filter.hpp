#pragma once
// Flo's wall estimate (paper 2.1): an extended Kalman filter over the state
// x = [d, psi]: d the perpendicular distance (m) from the robot's centre to the wall on its
// left, psi its heading relative to the wall (rad, positive = turned towards the wall).
// Odometry predicts (d' = -v sin psi, psi' = w); each left whisker that touches measures
// the distance along it to the wall: h_i(x) = (d - x_i sin psi - y_m cos psi) / cos psi,
// its mount at (x_i, y_m) in the robot frame, pointing left.
#include <Eigen/Dense>

namespace flo {

struct WallFilterConfig {
  double front_x = 0.12, rear_x = -0.12;  // whisker mounts along the robot (m)
  double mount_y = 0.18;                  // their lateral offset (m)
  double q_d = 1e-4;                      // process noise density of d (m^2/s)
  double q_psi = 4e-3;                    // of psi (rad^2/s)
  double q_odo = 0.05;                    // relative odometry noise of the motion (v*dt, w*dt)
  double r_whisker = 4e-6;                // whisker distance noise variance (m^2)
  double init_sd_d = 0.1, init_sd_psi = 0.3;
  double gate = 9.0;                      // innovation gate (chi^2, 1 dof); larger = a new wall
  // Updates in a row with both whiskers gated out before they are taken for a new wall (1:
  // at once). Two legs between Flo and the wall, each under one whisker at the same moment
  // (desks side by side, their legs 0.2 m apart against the whiskers' 0.24 m), are not one.
  int restart_after = 25;
};

class WallFilter {
 public:
  using Vec = Eigen::Vector2d;
  using Mat = Eigen::Matrix2d;

  explicit WallFilter(WallFilterConfig cfg = {}) : cfg_(cfg) {}

  // Predicts by dt seconds of body speed v (m/s) and turn rate w (rad/s).
  void predict(double v, double w, double dt);
  // One whisker: distance along it (m) for the one at mount x. Returns false when gated out.
  bool update_whisker(double mount_x, double distance_m);
  // Both left whiskers; initialises the filter when it holds no wall yet.
  void update(bool front_touch, double front_m, bool rear_touch, double rear_m);
  // Forgets the wall (no whisker touches any more).
  void reset() { valid_ = false, rejected_ = 0; }

  // The state from two simultaneous whisker distances, exactly (the measurement inverted).
  static Vec from_whiskers(double front_m, double rear_m, const WallFilterConfig& cfg);
  double expected(double mount_x) const;  // h(x) for the current state

  bool valid() const { return valid_; }
  double distance() const { return x_(0); }
  double angle() const { return x_(1); }
  const Vec& state() const { return x_; }
  const Mat& covariance() const { return P_; }
  void set(const Vec& x, const Mat& P) {
    x_ = x;
    P_ = P;
    valid_ = true;
    rejected_ = 0;
  }
  const WallFilterConfig& config() const { return cfg_; }

 private:
  WallFilterConfig cfg_;
  Vec x_ = Vec::Zero();
  Mat P_ = Mat::Identity();
  bool valid_ = false;
  int rejected_ = 0;  // updates in a row with both whiskers gated out
};

}  // namespace flo

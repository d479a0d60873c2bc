#pragma once
// Flo's left wheel stands out beyond its body (the sim's wheels reach 0.22 m from the
// centre, the body 0.18 m): following a wall at the set distance the wheel passes 7 cm
// from it, so a desk leg 5 cm from the wall, which the left whiskers feel but the front
// whiskers miss, hits the wheel. The left front whisker (ahead of the axle) feels such a
// thing first: each contact nearer than the wheel's reach plus a clearance is remembered
// in the odometry frame until the axle has passed it, and while one is ahead Follow turns
// out until it clears the wheel, then holds its heading past it.
#include <vector>

namespace flo {

struct WheelGuardConfig {
  bool enabled = false;                   // off: no advice (Follow is as without it); only the last leg is kept
  double mount_x = 0.12, mount_y = 0.18;  // the left front whisker (robot frame, pointing left)
  double wheel_reach = 0.22;              // m: the left wheel's outer edge from the centre
  double clearance = 0.02;                // m kept between the wheel's edge and what the whisker felt
  double behind = 0.06;                   // m behind the axle: passed (the leg's radius and margin)
  double ahead = 0.4;                     // m ahead: forgotten (Flo turned away from it)
};

class WheelGuard {
 public:
  enum class Advice { None, Hold, TurnOut };
  explicit WheelGuard(WheelGuardConfig c = {}) : cfg_(c) {}
  // One control tick: the odometry pose, whether a wall is being followed (the filter holds
  // one) and the left front whisker. Only with a wall is a near contact something between
  // Flo and it; without one the whisker feels what Flo is rounding (a leg's, a wall's end).
  void update(double x, double y, double theta, bool wall, bool front_touch, double front_m);
  // TurnOut: something ahead of the axle lies within the wheel's reach plus the clearance;
  // Hold: all that is ahead clears it (keep the heading until it is passed); None: nothing.
  Advice advice() const { return advice_; }
  void clear() { pts_.clear(), advice_ = Advice::None; }
  // Whether a leg between Flo and the wall was ever felt, and the last one (odometry frame),
  // enabled or not: legs along a wall are a desk's, whose legs and chairs a dump must not
  // drive into.
  bool felt() const { return felt_; }
  double last_x() const { return last_x_; }
  double last_y() const { return last_y_; }
  std::size_t remembered() const { return pts_.size(); }

 private:
  struct P {
    double x, y;
  };
  WheelGuardConfig cfg_;
  std::vector<P> pts_;
  Advice advice_ = Advice::None;
  bool felt_ = false;
  double last_x_ = 0, last_y_ = 0;
};

}  // namespace flo

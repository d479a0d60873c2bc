#pragma once
// Where Joh has looked at the floor lately, in its odometry frame: a coarse grid of the time
// each cell was last seen as free carpet by the free-space grid (paper 2.2). Flo leaves its
// piles anywhere along its walls at any time, and the camera finds a pile only while it is
// in view from about 0.9 to 3 m ahead; so Wander heads where the floor has not been looked
// at for a while instead of drifting at random. Built from Joh's own vision and odometry
// only. Pure logic.
#include <optional>
#include <vector>

#include "robots/joh/geometry.hpp"

namespace joh {

class LookMap {
 public:
  // cell_m: cell size; half_extent_m: the grid spans +-this around the odometry origin.
  LookMap(double cell_m, double half_extent_m);

  // A point of free floor in view at time t (odometry frame).
  void seen(const Point& p, double t);
  // The point where the free floor in view ends (a wall, a leg, a person) at time t. A cell
  // seen free again later (the person walked on) is no longer taken for one.
  void blocked(const Point& p, double t);
  // When the cell of p was last seen; a large negative number if never or outside.
  double last_seen(const Point& p) const;
  // How much floor (m^2) that has not been seen since now - stale_s lies in the corridor of
  // half-width w along heading phi (body frame of `pose`), from `near` to `far` ahead.
  double stale_along(const Pose& pose, double phi, double near, double far, double w, double now,
                     double stale_s) const;

  // The patrol's next goal (Wander): of the cells once seen as free floor (floor Joh can
  // reach and see, not the inside of the desk island, which the camera never sees) and not
  // tried lately, the one longest unseen, its age capped at max_age_s, less per_m seconds
  // for each metre from `from`; only cells unseen for min_age_s count, and none within
  // clear_m of where the floor was last seen to end (0: any), so that the goals keep off the
  // walls, where Flo sweeps. Its centre, or none.
  std::optional<Point> oldest_seen(const Point& from, double now, double min_age_s, double per_m,
                                   double max_age_s, double clear_m = 0.0) const;
  // A goal that was reached, or not in time: the cells within radius of p are not goals
  // again until min_age_s after now.
  void tried(const Point& p, double radius, double now);

  static constexpr double kNever = -1e9;

 private:
  int index(const Point& p) const;  // -1 outside
  bool near_blocked(int i, int j, int r) const;
  double cell_, half_;
  int n_;
  std::vector<float> t_;
  std::vector<float> tried_;  // when each cell was last a goal given up or reached
  std::vector<float> blocked_;  // when the free floor was last seen to end in each cell
};

}  // namespace joh

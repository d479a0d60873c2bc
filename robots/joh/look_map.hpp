#pragma once
// Where Joh has looked at the floor lately, in its odometry frame: a coarse grid of the time
// each cell was last seen as free carpet by the free-space grid (paper 2.2). Flo leaves its
// piles anywhere along its walls at any time, and the camera finds a pile only while it is
// in view from about 0.9 to 3 m ahead; so Wander heads where the floor has not been looked
// at for a while instead of drifting at random. Built from Joh's own vision and odometry
// only. Pure logic.
#include <vector>

#include "robots/joh/geometry.hpp"

namespace joh {

class LookMap {
 public:
  // cell_m: cell size; half_extent_m: the grid spans +-this around the odometry origin.
  LookMap(double cell_m, double half_extent_m);

  // A point of free floor in view at time t (odometry frame).
  void seen(const Point& p, double t);
  // When the cell of p was last seen; a large negative number if never or outside.
  double last_seen(const Point& p) const;
  // How much floor (m^2) that has not been seen since now - stale_s lies in the corridor of
  // half-width w along heading phi (body frame of `pose`), from `near` to `far` ahead.
  double stale_along(const Pose& pose, double phi, double near, double far, double w, double now,
                     double stale_s) const;

  static constexpr double kNever = -1e9;

 private:
  int index(const Point& p) const;  // -1 outside
  double cell_, half_;
  int n_;
  std::vector<float> t_;
};

}  // namespace joh

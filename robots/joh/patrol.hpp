#pragma once
// Wander's preferred heading (paper 2.2: Joh vacuums the open floor Flo cannot reach and
// looks for Flo's piles there). Flo follows the walls and leaves its piles about 0.6 m out
// from them, so Joh patrols a lane parallel to the nearest wall on one side, a little
// farther out: the piles come into the camera's view ahead, and Flo passes within the
// marker tracker's range. The lane's distance drifts slowly so that successive laps sweep
// new open floor. Pure function of the obstacle points (robot frame).
#include <deque>
#include <utility>
#include <vector>

#include "robots/joh/geometry.hpp"

namespace joh {

struct PatrolConfig {
  int side = 1;            // +1: the wall on the left (as Flo), -1: on the right
  double lane_m = 1.15;    // wanted distance to the wall, body centre
  double gain = 0.8;       // rad per metre of lane error
  double max_rad = 0.5;    // the most it turns towards or away from the wall
  double seek_rad = 0.0;   // no wall on that side: this heading (0: straight on until steering meets one)
  double reach_m = 1.7;    // a wall farther than this to the side is none
  double island_m = 18.0;  // a full turn towards the wall side within this travel: an island
  double escape_m = 4.0;   // then straight on (no lane) this far, to find another wall
};

// Distance to the nearest obstacle on `side` (points beside the body, from a little behind
// to a little ahead), or a negative value if there is none within reach_m.
double side_distance(const std::vector<Point>& obstacles, const PatrolConfig& c);

// The heading (robot frame, rad) that brings Joh to its lane along the wall.
double patrol_heading(const std::vector<Point>& obstacles, const PatrolConfig& c);

// Along a room's walls with the wall on its left, Joh turns right by a full turn per lap;
// around furniture in the middle (a desk island) it turns left: a full turn towards the
// wall side within island_m of travel says the "wall" is an island, to be left.
class IslandMonitor {
 public:
  explicit IslandMonitor(const PatrolConfig& c) : c_(c) {}
  // Odometry increments: travel (m) and heading change (rad). True on an island.
  bool update(double ds, double dtheta);
  void reset() { samples_.clear(), path_ = turn_ = 0; }

 private:
  PatrolConfig c_;
  std::deque<std::pair<double, double>> samples_;  // (path, net turn), every 5 cm
  double path_ = 0, turn_ = 0;
};

}  // namespace joh

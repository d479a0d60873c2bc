#pragma once
// Measures Flo against the world's truth (issue "Flo end to end"):
// - wall following: the distance from Flo's centre to the wall on its left, sampled while
//   Flo moves with both left whiskers on the wall where it is straight (the same distance `span` ahead and behind along Flo's heading,
//   nearer than `reach`, on the left) and has been for `settle_s`, against the set distance;
// - landmarks: the true ones of the floor plan (poles: legs and columns; outer corners:
//   exposed box corners; inner corners: where two boxes' sides meet; walls: exposed sides
//   of at least 1 m; doors: a door's gap while it is open, and the corners its open leaf
//   makes), which of them Flo's left whiskers have passed (touched: a pole or outer corner
//   within a few cm of a contact, an inner corner within `inner_pass`, a wall along 1 m),
//   and each landmark Flo reports, placed by Flo's true pose at the report, matched to the
//   nearest true one of its kind.
// No LCM: the sim's bridge feeds it; tests use it in-process.
#include <map>
#include <string>
#include <vector>

#include "sim/world/world.hpp"

namespace cleaning::sim {

struct FloMeterConfig {
  double set_distance = 0.29;  // Flo's wall.set_distance_m (config/flo.yaml)
  double reach = 0.45, span = 0.4, tol = 0.01, settle_s = 2.0;
  double min_speed = 0.05;  // m/s: along the wall (a robot standing still follows nothing)
  double pole_pass = 0.02, outer_pass = 0.05, inner_pass = 0.35, door_pass = 0.5, wall_pass_length = 1.0;
  double pole_match = 0.12, corner_match = 0.3, door_match = 0.6, wall_match = 0.1;
};

struct LandmarkCount {
  int reported = 0, real = 0, passed = 0, passed_reported = 0;
};

struct FloMeterSummary {
  int wall_samples = 0;
  double wall_rms = 0;  // NaN without samples
  LandmarkCount all;
  std::map<std::string, LandmarkCount> by_kind;
};

class FloMeter {
 public:
  FloMeter(const World& world, int robot, FloMeterConfig cfg = {});

  // Call once per control tick (any fixed rate).
  void sample(const World& world);
  // Flo reported a landmark of `kind` at (rel_x forward, rel_y left) of itself, now.
  // Returns whether it is real.
  bool report(const World& world, const std::string& kind, double rel_x, double rel_y);

  FloMeterSummary summary() const;
  int robot() const { return robot_; }

  struct True {
    std::string kind;
    double x = 0, y = 0, x2 = 0, y2 = 0;  // a point, or a wall side from (x, y) to (x2, y2)
    double radius = 0;                    // poles
    int door = -1;                        // doors: index in the scenario
    bool passed = false, reported = false;
    bool behind_door = false;             // on floor reached only through a door (the corridor)
    double lo = 1e9, hi = -1e9;           // walls: the span of contacts along the side
  };
  const std::vector<True>& truth() const { return true_; }

 private:
  FloMeterConfig cfg_;
  int robot_;
  std::vector<True> true_;
  // Whether Flo, on its side of the door (behind it or in the lab), can touch or report l.
  static bool onFlosSide(const True& l, bool flo_behind_door);
  double straight_since_ = -1;
  int samples_ = 0;
  double sq_ = 0;
  std::map<std::string, LandmarkCount> reports_;
};

}  // namespace cleaning::sim

#pragma once
// Litter as kinematic particles rather than ODE bodies: a few hundred dynamic bodies
// would cost more than the two robots together, and the brush and the vacuum only need
// "is it under the tool", which is a point-in-footprint test per tool update.
#include <vector>

#include "sim/world/floor_plan.hpp"
#include "sim/world/scenario.hpp"
#include "sim/world/types.hpp"

namespace cleaning::sim {

struct Pile {
  double x = 0, y = 0;
  int robot = -1;  // who dumped it
  int size = 0;
  double t = 0;
};

class Litter {
 public:
  // Places the scenario's litter: the explicit points, then `wall_zone` particles within
  // wall_zone_m of a wall and `open_floor` particles beyond it, on reachable floor clear
  // of obstacles, from the litter seed. Throws ScenarioError naming file, line and key.
  Litter(const Scenario& s, const FloorPlan& plan);

  const std::vector<Particle>& particles() const { return particles_; }
  const std::vector<Pile>& piles() const { return piles_; }

  // Flo's brush: particles on the floor (or in piles) under the brush footprint join the
  // brush while it holds fewer than its capacity; carried ones move with the robot.
  void brush(int robot, const Pose2& pose, const BrushSpec& b);
  int inBrush(int robot) const;
  // Releases the brush's load as a pile centred under the brush; returns its size. The
  // brush does not take that pile up again until it has moved clear of it.
  int dump(int robot, const Pose2& pose, const BrushSpec& b, double t, const FloorPlan& plan);
  // Joh's vacuum: removes floor and pile particles under the nozzle that are at least
  // wall_margin from every obstacle; returns how many it removed now.
  int vacuum(const Pose2& pose, const VacuumSpec& v, const FloorPlan& plan);

  LitterCounts counts() const;

 private:
  std::vector<Particle> particles_;
  std::vector<Pile> piles_;
  std::vector<int> brush_load_;  // per robot
  // Per robot: the pile it just dumped with its brush down, left alone until the brush
  // has moved off it (otherwise it would sweep it straight back up).
  std::vector<int> fresh_pile_;
  std::vector<double> pile_radius_;
};

}  // namespace cleaning::sim

#pragma once
// People and doors give way to the robots: a kinematic actor has unlimited force, so one
// that walks or swings on into a robot caught against furniture or a wall squeezes it
// until ODE's penetration correction flings it across the lab or flips it over (Flo,
// seed 2, t 141.6 s: the closing corridor door wedged it against the wall; it left at
// 3.5 m/s and lay upside down, wheels turning, for the rest of the run). A person in a
// real lab stops for a robot in the way, and a door pushed shut stops at an obstacle.
// Pure 2-D geometry on the floor; world_actors.cpp decides each step from it.
#include "sim/world/scenario.hpp"
#include "sim/world/types.hpp"

namespace cleaning::sim {

// A robot's outline on the floor: a rectangle of half sizes hx (along its heading) and
// hy (across), centred on its pose. Includes the wheels and a bumper, which stand out.
struct Footprint {
  Pose2 pose;
  double hx = 0, hy = 0;
};
Footprint footprintOf(const RobotSpec& spec, const Pose2& pose);

// Distance from a point to the footprint (0 inside it).
double distanceTo(const Footprint& f, Vec2 p);
// Distance from a segment (a door's leaf) to the footprint (0 when they cross).
double distanceTo(const Footprint& f, Vec2 a, Vec2 b);

// How close an actor's surface comes to a robot before it stops.
constexpr double kGiveWayMargin = 0.02;
// A person who has waited this long steps around the robot: it walks on and its body
// passes the robot without contact until it is clear (we do not plan the detour). Two
// people waiting on either side of a robot wedged against a pole held it for 135 s
// (Flo, seed 1) when they only waited.
constexpr double kPatience = 3.0;

// A move from `now` to `next` (distances from the actor's surface axis to a robot) is
// refused when it ends within the margin and closer than it started: moving away, or
// along, is always allowed, so an actor a robot drove into can still leave.
inline bool refused(double now, double next, double reach) { return next < reach + kGiveWayMargin && next < now; }

}  // namespace cleaning::sim

#pragma once
// Things that move on their own schedule: people walking their paths, doors opening and
// closing, the lighting. Each is a pure function of sim time, so runs repeat exactly.
// The world walks its people and swings its doors by these schedules, but holds an actor
// back while a robot is in its way (give_way.hpp): a person's schedule time then lags.
#include "sim/world/scenario.hpp"

namespace cleaning::sim {

struct ActorState {
  Pose2 pose;
  double vx = 0, vy = 0, omega = 0;  // for contacts with the robots
};

// Walks the path at `speed`, pausing `pause_s` at each waypoint; loops, or walks back.
ActorState personAt(const PersonSpec& p, double t);

// 0 closed .. 1 open; the leaf swings at constant angular speed between the two.
double doorOpenAt(const DoorSpec& d, double t);
// The leaf's pose: its centre, heading along the leaf, and angular velocity.
ActorState doorLeafAt(const DoorSpec& d, double t);
// The leaf at opening `f`, moving to `f_next` in `dt` (the world's door, which stops for
// a robot in its way and so can lag its schedule).
ActorState doorLeafFor(const DoorSpec& d, double f, double f_next, double dt);

double brightnessAt(const LightingSpec& l, double t);

}  // namespace cleaning::sim

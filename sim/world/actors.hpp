#pragma once
// Things that move on their own schedule: people walking their paths, doors opening and
// closing, the lighting. Each is a pure function of sim time, so runs repeat exactly.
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

double brightnessAt(const LightingSpec& l, double t);

}  // namespace cleaning::sim

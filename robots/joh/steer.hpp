#pragma once
// Obstacle avoidance for Joh's driving CMs: for candidate headings, the free run of a
// corridor as wide as the body, from the free-space grid's obstacle points (the camera sees
// the floor from about 0.9 m ahead) and the sonar ring's echoes (near and to the sides);
// the heading that is open and nearest the desired one wins. Pure function.
#include <cstdint>
#include <vector>

#include "robots/joh/config.hpp"
#include "robots/joh/geometry.hpp"

namespace joh {

struct SonarScan {
  bool valid = false;
  std::vector<double> angle, range;  // robot frame, from the ring
  double max_range = 3.0;
  double ring_radius = 0.2;
  int64_t utime = 0;               // of the scan
};

// Echoes as points in the robot frame (each beam as three points across its width).
std::vector<Point> sonar_points(const SonarScan& s);
// Free run along heading phi (robot frame) of a corridor of half-width w, capped at horizon.
double clearance(const std::vector<Point>& obstacles, double phi, double half_width, double horizon = 3.0);

struct Steer {
  double v = 0, w = 0;
  double heading = 0;     // chosen, robot frame
  double ahead = 0;       // free run straight ahead
  bool blocked = false;   // turning on the spot
};

// desired: heading wanted (robot frame, rad); speed: cruising speed.
Steer steer(const std::vector<Point>& obstacles, double desired, double speed, const JohConfig& c);

}  // namespace joh

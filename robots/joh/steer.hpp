#pragma once
// Obstacle avoidance for Joh's driving CMs: for candidate headings, the free run of a
// corridor as wide as the body, from the free-space grid's obstacle points (the camera sees
// the floor from about 0.9 m ahead) and the sonar ring's echoes (near and to the sides);
// the heading that is open and nearest the desired one wins. Pure function.
#include <cstdint>
#include <optional>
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

// The nearest echo nearer the centre than `within` (range from the ring plus its radius),
// of beams behind the axle only when behind_only; none at max range.
struct NearEcho {
  double distance = 0, bearing = 0;  // from the centre; robot frame
};
std::optional<NearEcho> nearest_echo(const SonarScan& s, double within, bool behind_only = false);

// A command (v, w) made safe for what stands beside Joh: turning, the corners of its box
// sweep out to c.turn_corner_m from the centre, so an echo nearer than that plus the
// margin may be struck, at any bearing: beside, and ahead or behind too (the front edge's
// corner passes 0.25 m straight ahead 23 deg into a turn). People stop beside a robot,
// and behind it; Joh turning on the spot hit them. A turn that swings the nearest corner away
// from the nearest such echo goes ahead; another waits while Joh moves straight away from
// it (back from one ahead of the axle, on from one behind it), or, with no way out along
// the axis, becomes that turn. Unchanged when nothing is that near, or the guard is off.
struct TurnGuarded {
  double v = 0, w = 0;
  bool held = false;  // the turn was held
};
// How far (deg, 0-89; 90: not within a quarter turn) the box turns, dir +1 left or -1 right,
// before p (robot frame) is within 2 cm of it (turn_guard.half_length_m, half_width_m).
double sweep_contact_deg(const Point& p, double dir, const JohConfig& c);

// `remembered`: echoes of earlier scans in the robot frame (turn_guard.echo_memory): a chair
// leg behind lies between the beams, and the rear beam hears it only as it sweeps past.
TurnGuarded turn_guard(const SonarScan& s, double v, double w, const JohConfig& c,
                       const std::vector<Point>& remembered = {});

}  // namespace joh

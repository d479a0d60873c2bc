#pragma once
// What Flo's behaviours see each control tick, and what they command. Plain values so that
// the controller runs the same against LCM/CAN (main.cpp) and against the world in tests.
#include <string>
#include <vector>

namespace flo {

struct Whisker {
  double distance_m = 0, length_m = 0, deflection = 0;
};

struct Sensors {
  double t = 0;               // s
  bool whiskers_valid = false;
  Whisker left_front, left_rear, front_left, front_right;
  bool sonar_valid = false;
  std::vector<double> sonar_angle, sonar_range;  // robot frame (rad), m
  double sonar_max = 3.0;
  double x = 0, y = 0, theta = 0;  // odometry pose (m, rad)
  bool motors_ready = true;
};

// A radio message for Joh (RADIO_TX_FLO), see announce.hpp for the payload.
struct Announcement {
  std::string kind;
  std::vector<unsigned char> payload;
};

struct Command {
  double v = 0, w = 0;   // body speed (m/s) and turn rate (rad/s)
  double tool = 0;       // brush (rad/s): > 1 down, 0 lifted (dumps)
  std::vector<Announcement> announcements;
};

}  // namespace flo

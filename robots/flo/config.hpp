#pragma once
// Flo's controller parameters (config/flo.yaml). Every key is read here, so that a typo in
// the file is an error naming the file and line (pal::Params::finish).
#include <string>

#include "pal/core/params.hpp"
#include "robots/flo/landmarks.hpp"
#include "robots/flo/pid.hpp"
#include "robots/flo/stuck_monitor.hpp"
#include "robots/flo/wall_filter.hpp"
#include "robots/flo/wheel_guard.hpp"

namespace flo {

struct FloConfig {
  std::string network;           // ABBA network file (relative: to the config folder's parent)
  double control_dt = 0.01;      // s, one control tick
  double start_s = 0.0;          // s of the clock: Flo starts moving then, whenever its drives came up
                                 // before (their bring-up takes a varying number of ticks)
  double radio_odometry_s = 1.0; // Flo's odometry to Joh this often, best effort (0: never; main.cpp)
  // Wall following.
  double set_distance = 0.29;    // m, robot centre to wall: the brush (to y=+0.30) reaches it
  double follow_speed = 0.2;     // m/s
  double max_turn = 1.5;         // rad/s
  PidConfig pid{12.0, 1.0, 12.0, -1.5, 1.5, 0.05};
  WallFilterConfig filter;
  double whisker_touch = 0.02;   // deflection above which a whisker touches
  double front_hit = 0.15;       // front whisker deflection that is a hit (FrontHit)
  double wall_hold_s = 0.3;      // ObstacleOnLeft stays true this long after the last contact
  // Brush.
  double brush_sweep = 20.0;     // rad/s: brush down (the drive node lowers it above 1 rad/s)
  double brush_x = -0.25, brush_y = 0.05;  // brush centre in the robot frame (pile position)
  // DumpLitter.
  double dump_turn_away = 1.5708;     // rad turned right, away from the wall
  double dump_turn_back = 2.3562;     // rad turned left after the dump, back towards the wall
  double dump_speed = 0.2;            // m/s driving out
  double dump_turn_rate = 1.0;        // rad/s
  double dump_min_travel = 0.55;      // m driven out before the clearance check
  double dump_max_travel = 2.0;       // m: without open floor by then, turn and try another line
  double dump_leg_distance = 0.0;     // m: a dump begins this far from the last leg along the wall
  double dump_give_up_s = 0.0;        // s: without open floor by then, give up until the next Timer (0: never)
  double dump_lift_s = 0.0;           // s: held still after lifting the brush, while it spins down and lets go
  double clear_max_s = 20.0;          // s: following on past legs before a dump at most
  double dump_clearance = 0.6;        // m: every sonar range must exceed this to dump
  double dump_front_block = 0.35;     // m: a front sonar below this turns instead of driving
  double dump_ahead_left = 0.0;       // m: driving out, a front-left (45 deg) echo nearer turns too (0: off)
  // ReverseTurn / Stop.
  double seek_speed = 0.2;            // m/s straight ahead to find a wall
  double hit_turn_s = 0.8;            // s turning right after a front hit
  double corner_memory_s = 4.0;       // after losing a wall this recently, arc round its end
  double seek_ahead_left = 0.0;       // m: seeking straight, a front-left (45 deg) echo nearer turns right (0: off)
  double corner_speed = 0.12;         // m/s round an outer corner
  double corner_turn = 0.7;           // rad/s round an outer corner (left)
  double corner_creep = 0.03;         // m/s while turning right at a front contact (inner corner)
  bool leave_doors = false;           // a door recognised is left as an island, not gone through
  double island_travel = 10.0;        // m: a full left turn within this is circling an island
  bool island_by_sonar = false;       // leave it towards the sonar's most open side (else a quarter turn right)
  double corner_hold_s = 0.6;         // s: go on turning right this long after the front is free
  double stop_reverse_speed = 0.06;   // m/s backing off a front hit
  double stop_turn = 0.9;             // rad/s right while backing off
  double front_sonar_hit = 0.12;      // m: a forward sonar closer than this is a hit too
  double backout_s = 0.0;             // s backing straight out when wedged
  double backout_speed = 0.1;         // m/s
  double hit_hold_s = 0.5;            // s: FrontHit stays true this long after the hit
  // The wedge check (wheels slipping while the sonar sees no motion), with the sonar ring.
  StuckMonitorConfig stuck;
  // The left wheel kept clear of what the left front whisker feels (its mount from `filter`).
  WheelGuardConfig guard;
  // Landmark detectors (the whisker mounts are taken from `filter`).
  LandmarkConfig landmarks;

  static FloConfig load(pal::Params& p);
};

}  // namespace flo

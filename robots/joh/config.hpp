#pragma once
// Joh's controller parameters (config/joh.yaml). Every key is read here, so that a typo in
// the file is an error naming the file and line (pal::Params::finish).
#include <string>

#include "pal/core/params.hpp"
#include "robots/base/reliable_radio.hpp"
#include "robots/joh/flo_reckoning.hpp"
#include "robots/joh/pile_places.hpp"
#include "vision_server/sensing/camera_model.hpp"

namespace joh {

struct PidGains {
  double kp = 2.0, ki = 0.0, kd = 0.3, i_limit = 0.5, out_limit = 1.2;
};

struct JohConfig {
  std::string network;              // ABBA network file (relative: to the config folder)
  double control_dt = 0.01;
  cleaning::vision::CameraModel camera;  // Joh's own camera (the image-to-floor transform)
  int grid_cols = 16, grid_rows = 12;    // the vision server's free-space grid over the image
  double vacuum_rad_s = 20.0;       // tool speed: the vacuum is on above 1 rad/s
  // Vision freshness (arrival time at Joh): older results stop counting.
  double vision_stale_s = 3.0;      // no vision message this long: VisionOk false
  double free_space_keep_s = 2.5;   // obstacle points of the free-space grid kept this long
  double max_obstacle_range_m = 3.5;
  // Steering (obstacle avoidance on free space and sonar).
  double speed = 0.25;              // m/s cruising
  double half_width = 0.26;         // m: corridor the body needs
  double stop_clearance = 0.45;     // m: less ahead than this turns on the spot
  double slow_clearance = 1.2;      // m: full speed beyond this
  double turn_gain = 1.5;           // rad/s per rad of heading error
  double max_turn = 1.0;            // rad/s
  double sonar_stop = 0.40;         // m: a sonar this close in the corridor blocks it
  double wander_turn_bias = 0.25;   // score per rad of turning away from straight ahead
  double echo_memory_s = 0.0;       // s: steering avoids sonar echoes this old too (0: the last scan only)
  // Looking for litter (Wander): head where the floor has not been seen for look_stale_s.
  bool look_on = true;              // off: Wander drifts from side to side as it did before
  double look_cell_m = 0.25;        // the look map's cells
  double look_extent_m = 20.0;      // it spans +-this around the odometry origin
  double look_range_m = 2.8;        // free floor seen nearer than this counts as looked at
  double look_stale_s = 120.0;      // floor not seen this long is worth looking at again
  double look_half_width_m = 0.5;   // the view's corridor along a heading
  double look_near_m = 0.6;
  double look_replan_s = 1.0;       // the heading to look along is chosen this often
  double look_turn_cost = 1.0;      // m^2 of stale floor per rad of turning away from ahead
  double look_max_turn = 1.0;       // rad: headings considered
  double look_min_gain = 0.3;       // m^2: less stale floor than this anywhere: drift as before
  double look_turn_bias = 1.0;      // steering's pull to that heading (steer.turn_bias's role)
  // The patrol (look_map.hpp oldest_seen): Wander heads for the floor seen longest ago.
  bool patrol_on = false;           // off: only the corridor ahead is weighed (look.* above)
  double patrol_per_m = 20.0;       // s of age a goal 1 m further must have over a nearer one
  double patrol_max_age_s = 600.0;  // ages are capped at this
  double patrol_timeout_s = 60.0;   // a goal not seen again by then is given up
  double patrol_reach_m = 0.8;      // nearer than this: reached
  double patrol_clear_m = 0.0;      // goals at least this far from where the floor was seen to end (0: anywhere)
  double patrol_tried_m = 0.75;     // a goal reached or given up keeps the cells this near from being goals
  // Vacuum servo (interest operator target, PID on bearing).
  PidGains pid;
  double vacuum_speed = 0.18;       // m/s approaching litter
  double vacuum_pass_m = 0.12;      // done when the target is this far behind the nozzle
  double vacuum_straight_m = 0.0;   // litter (or a blind pass's estimate) this near and nearly ahead is driven
  double vacuum_straight_lateral_m = 0.06;  // straight over (0: off), not steered on: see VacuumCm
  double litter_merge_m = 0.35;     // detections this close are the same pile
  double litter_min_strength = 0.25;
  double litter_max_range_m = 3.0;
  double litter_seen_hold_s = 2.5;  // LitterInView held this long after a sighting (radio latency)
  double litter_blind_s = 12.0;     // a target in the blind zone ahead is kept this long
  // A target that frames should show and do not loses 2 hits and 0.5 s of its last sighting
  // per miss: each such frame (0), or each this many seconds of such frames, so the rule
  // does not harden as more of the server's frames cross the radio link.
  double litter_miss_every_s = 0.0;
  double blind_zone_m = 0.95;       // the camera sees the floor from about this far ahead
  // Bump reflex.
  double bump_hold_s = 2.2;         // Bump stays true this long after a press
  double bump_reverse_s = 1.0, bump_reverse_speed = 0.12, bump_turn_rate = 1.0;
  bool bump_guard_behind = false;   // the reflex's turns guarded (turn_guard) while an echo behind is within the corners' reach
  double bump_turn_s = 1.2;         // the turn after backing off; still pressed then: again, the other way
  double blacklist_m = 0.45, blacklist_s = 120.0;  // a bumped target: ignored there this long
  double stuck_window_s = 5.0;      // odometry moved but no sonar range changed in this long: stuck
  double stuck_sonar_m = 0.05;
  double stuck_hold_s = 3.0;        // the escape (back off, turn) lasts this long
  double approach_range_m = 0.9;    // an echo this near, closing faster than approach_speed
  double approach_speed = 0.3;      // m/s (after Joh's own motion): someone walking at Joh
  int approach_scans = 2;           // ...in this many sonar scans running
  double approach_near_m = 0.0;     // ...or, an echo nearer than this, in approach_near_scans (0: no such rule)
  int approach_near_scans = 2;
  double dodge_hold_s = 1.8;        // Dodge moves away this long
  // A turn sweeps the box's corners out to corner_m from the centre: with an echo beside
  // Joh within that (and the margin), it first moves straight away (turn_guard, steer.hpp).
  double turn_corner_m = 0.29;      // hypot(0.20 + 0.03, 0.18); 0: off
  bool turn_echo_memory = false;    // the guard judges the remembered echoes (steer.echo_memory_s) too
  bool turn_exact = false;          // the safe way by sweeping the box, not by the echo's quadrant
  double turn_half_length_m = 0.23; // the box swept: 0.20 + the bumper's 0.03
  double turn_half_width_m = 0.18;
  double turn_margin_m = 0.05;
  double turn_away_speed = 0.1;     // m/s
  double turn_away_half_width = 0.2;  // m: the box's (0.18) and a margin: along the axis, what is beside beyond this passes
  // Someone walked at Joh (the dodge's approach) this recently: they may stand beside it
  // (people give way and wait), so even the turns of the CMs that clear Command::guard_turn
  // for furniture (Vacuum, BumpReflex) are guarded. 0: off.
  double turn_person_s = 0.0;
  // Backing (the bump reflex, Dodge, a pile's blind zone): an echo behind within this of the
  // centre, in a corridor as wide as the box, stops the reverse (people stand behind Joh).
  // 0: off.
  double reverse_clear_m = 0.0;
  // Flo.
  double flo_seen_hold_s = 2.5;     // FloInView held this long after a visible pose (frame time)
  double flo_known_s = 30.0;        // a pose of Flo this recent is where Joh looks for it
  double flo_look_s = 14.0;         // the slow circle looking for Flo lasts this long
  double flo_look_far_s = 14.0;     // ... when Flo was not seen within flo_known_s (far off, out of the finder's range)
  bool flo_look_spares_litter = false;  // ... and not at all while litter is in view
  double flo_scan_rad_s = 0.5;      // turn rate of that circle
  double dump_timeout_s = 45.0;     // dump_start with no pile report: forgotten
  double place_wait_s = 3.0;        // wait this long for Flo's poses around the report's time
  double place_window_s = 2.0;      // poses of Flo within this before the report are averaged
  double flo_max_range_m = 2.7;     // sightings of Flo farther than this are the finder's mistakes
  double flo_max_turn = 1.0;        // rad/s: Flo's fastest turn (its dump's), for carrying its heading on
  double follow_m = 1.8;            // FollowFlo keeps Flo this far ahead
  double track_near_m = 1.0;        // closer to Flo than this: back away while tracking
  FloReckoningConfig reckon;        // Flo's pose from its odometry between sightings (flo.reckon)
  // Piles.
  double pile_view_m = 1.4;         // GoToPile stops this far short, facing the pile
  double pile_back_off_speed = 0.12;  // m/s: too near a pile for the camera, GoToPile backs off this fast
  int look_back_hits = 3;           // a target seen in this many frames is a pile: look back at it once vacuumed (0: never)
  double look_back_m = 0.6;         // ...unless looked back at within this...
  double look_back_every_s = 60.0;  // ...this recently
  double look_back_expire_s = 40.0; // a look back not done by then is dropped
  double look_back_view_m = 1.35;   // a look back is searched from this far: nearer, the pile is cut by the view's edge
  double pile_facing_rad = 0.35;
  double pile_search_s = 10.0;      // at the pile: look, then sweep; then a blind pass
  bool search_own_time = false;     // ...on SearchPile's own active time, not since it first began
  double pile_expire_s = 180.0;
  double pile_done_m = 0.5;         // a vacuumed target this close to a pile estimate finishes it
  double pile_done_near_m = 0.0;    // ...but one the camera has not placed, from litter farther than this: looked at again (0: off)
  int pile_refine_hits = 3;         // a target seen in this many frames near a pile's estimate is that pile: the
                                    // estimate moves to it (0: never)
  double pile_refine_m = 0.8;       // ...near: within this of where the estimate was first placed (reckoned, a place)
  double pile_refine_seen_m = 0.3;  // ...for a pile seen made
  double pile_refine_before_s = 5.0;  // ...and first seen no earlier than this before the report (Flo leaves the
                                      // pile ~3 s before it)
  PilePlacesConfig places;          // where piles were found, looked at again (pile_places.hpp)
  double track_resend_s = 3.0;      // no VISION_FLO this long while vision is up: ask again
  robots::RetryConfig radio;

  static JohConfig load(pal::Params& p);
};

}  // namespace joh

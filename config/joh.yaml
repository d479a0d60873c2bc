# joh: the controller (paper sections 2 and 2.2)
control_hz: 100
lockstep_settle_timeout_s: 2.0    # lockstep: longest wait for the drives' answers in a tick (then
                                  # 50 ms until they answer again: a dead drive does not stall the run)
network: networks/joh.yaml        # relative to config/
motor_bus:                        # the CANopen master (robots/motor/master)
  wheel_radius: 0.05              # m, as the sim's robot
  wheel_base: 0.34                # m
  odometry_variance_per_metre: 1.0e-4
  max_wheel_velocity: 20.0        # rad/s
camera:                           # Joh's camera (as the sim's, sim/world/camera/camera_model.hpp)
  width: 320
  height: 240
  fx: 290.0
  fy: 290.0
  cx: 159.5
  cy: 119.5
  k1: -0.18
  k2: 0.03
  height_m: 0.80
  tilt_rad: 0.4363
  forward_m: 0.12
free_space_grid: {cols: 16, rows: 12}   # the vision server's carpet grid over the image
vacuum:
  on_rad_s: 20.0                  # the tool motor: on above 1 rad/s
  speed_m_s: 0.18                 # approaching litter
  pass_m: 0.12                    # done when the litter is this far behind the nozzle
  straight_m: 0.3                 # litter (or a blind pass's estimate) this near and within straight_lateral_m of the
  straight_lateral_m: 0.06        # axis is driven straight over, not steered on (0: off): on top of it the bearing swings
                                  # past +-90 deg and the servo turned on the spot (seed 7: 20 s, 9 cm short of a pile's
                                  # centre). With pile.search_own_time, team seeds 1-12, 900 s, against both off: piles seen
                                  # made and vacuumed within 180 s 14 of 18 against 9 of 18, litter removed 0.483 against
                                  # 0.481 (paired +0.002, SE 0.063), Joh's collisions 45 against 29 (chair legs 27 against 7,
                                  # people 2 against 12, the book 15 against 10); this alone: 8 of 14, 0.476
  pid: {kp: 2.0, ki: 0.1, kd: 0.2, i_limit: 0.5, out_limit: 1.0}   # on the bearing (rad) -> turn rate
vision:
  stale_s: 3.0                    # no result this long: VisionOk false (results take ~1 s over 9600 bit/s)
  free_space_keep_s: 3.0
  max_obstacle_range_m: 3.5
steer:
  speed_m_s: 0.35
  half_width_m: 0.26
  stop_clearance_m: 0.45
  slow_clearance_m: 1.2
  turn_gain: 1.5
  max_turn_rad_s: 1.0
  sonar_stop_m: 0.40
  turn_bias: 0.25
  echo_memory_s: 1.5              # sonar echoes this old are avoided too, in odometry (0: the last scan only): a chair leg
                                  # grazes a beam only now and then. Team 900 s lockstep, seeds 1-12, against 0: litter
                                  # removed 0.517 against 0.460 (paired +0.057, SE 0.056), Joh's collisions 7.0 against
                                  # 11.3 a run (paired -4.3, SE 2.7)
look:                             # Wander looks where the floor was not seen lately (robots/joh/look_map.hpp)
  on: true
  cell_m: 0.25
  extent_m: 20.0                  # the map spans +-this around the odometry origin
  range_m: 2.8                    # free floor seen nearer than this counts as looked at
  stale_s: 120.0                  # Flo leaves a pile about every minute and a half
  half_width_m: 0.5
  near_m: 0.6
  replan_s: 1.0
  turn_cost: 1.0                  # m^2 of stale floor per rad of turn
  max_turn_rad: 1.0               # headings considered (the camera sees +-0.5 rad: floor abeam always looks stale)
  min_gain_m2: 0.5
  turn_bias: 1.0
  patrol:                         # the floor seen longest ago, anywhere Joh has seen floor (look_map.hpp oldest_seen)
    on: false                     # off: only the corridor ahead is weighed (the keys above). On, team seeds 1-6
                                  # vacuumed 0.50/0.105/0.1625/0.3675/0.3675/0.3625 against 0.3025/0.37/0.475/0.6025/0.5/0.305
                                  # off: Joh at the walls put Flo off its path (10-18 Flo collisions, against 1-11)
    per_m_s: 20.0                 # s of age a goal 1 m further must have over a nearer one
    max_age_s: 600.0              # ages capped at this
    timeout_s: 60.0               # a goal not seen again by then is given up
    reach_m: 0.8                  # nearer than this: reached
    tried_m: 0.75                 # a goal reached or given up keeps the cells this near from being goals for stale_s
    clear_m: 0.0                  # goals this far from where the floor was seen to end (0: anywhere). With the patrol on
                                  # and 1.0, team seeds 1-6 vacuumed 0.3175/0.3025/0.43/0.2675/0.3975/0.48 (mean 0.366,
                                  # off 0.474): driving to them through the furniture, Joh bumped 18-45 times (7-18 off)
litter:
  merge_m: 0.35
  min_strength: 0.25
  max_range_m: 3.0
  seen_hold_s: 2.5
  blind_s: 12.0
  blind_zone_m: 0.95
  miss_every_s: 0.0               # a target frames should show and do not: a miss per frame (0) or per this much
                                  # frame time (tuned per frame at ~2.3 litter results a second over the radio)
bump:
  hold_s: 2.2
  reverse_s: 1.0
  reverse_speed_m_s: 0.12
  turn_rad_s: 1.0
  turn_s: 1.2                     # still pressed after backing off and turning: again the other way, in an arc
  guard_behind: true              # its turns guarded (turn_guard) while an echo behind the axle is within the corners' reach:
                                  # people give way and stand behind Joh, and the reflex's turn swung a back corner into
                                  # them (seed 1, 330 s: alice). Measured with turn_guard.reverse_clear_m below (see there)
  blacklist_m: 0.45
  blacklist_s: 120.0
stuck:                            # wheels turning, nothing moving (high-centred on a cable)
  window_s: 5.0
  sonar_change_m: 0.05
  hold_s: 3.0
turn_guard:                       # turning sweeps the box's corners (steer.hpp turn_guard)
  corner_m: 0.29                  # their reach from the centre: hypot(0.20 + 0.03 bumper, 0.18) (0: off)
  echo_memory: false              # the guard also judges the remembered echoes (steer.echo_memory_s: a chair leg behind lies
  exact: false                    # between the beams), and `exact` takes the safe way by sweeping the box (half_length_m,
  half_length_m: 0.23             # half_width_m), not by the echo's quadrant, which is wrong off the front and rear edges
  half_width_m: 0.18              # (the rear edge struck chair legs 12-16 cm off the axis). Both off: on, team seeds 1-12
                                  # (with vacuum.straight_m and pile.search_own_time) struck chair legs and desks 3 times
                                  # against 27, but people 126 against 2 (every seed: a person's echoes remembered where they
                                  # walked hold the turns of Dodge), removed 0.476 against 0.483 (paired -0.007, SE 0.065)
  margin_m: 0.05
  speed_m_s: 0.1                  # straight away from what is beside Joh first
  away_half_width_m: 0.2          # the box's half width and 2 cm: moving along the axis, an echo beside beyond this passes
  person_s: 8.0                   # this long after someone walked at Joh (the dodge's approach), the turns of Vacuum and
                                  # BumpReflex are guarded too: people give way and stand beside Joh, and its reflex turned
                                  # into them. Team seeds 1-12, 900 s lockstep, with 8 against 0: Joh's collisions with
                                  # people 14 against 43, furniture 11 against 12, the book 24 against 32; bumps 114 against
                                  # 153; litter removed 0.563 against 0.502 (paired +0.061, SE 0.021). 20 s on the same
                                  # seeds: people 7, furniture 19, the book 22, removed 0.523 (paired -0.040 against 8,
                                  # SE 0.036): fewer people struck, more furniture, no gain. 0: off
  reverse_clear_m: 0.30           # backing (the bump reflex, Dodge, the turn guard, a pile's blind zone) stops while an echo
                                  # behind, in a corridor as wide as the box, is nearer the centre than this (0: off). With
                                  # bump.guard_behind, team seeds 1-12, 900 s lockstep, against both off: Joh's collisions with
                                  # people 5 against 14, furniture 8 against 11, the book 27 against 24; Flo's 34 against 38;
                                  # litter removed 0.535 against 0.563 (paired -0.028, SE 0.045; 4 seeds of 12 at 60% both).
                                  # This alone: people 12, furniture 10, removed 0.533
dodge:                            # people walk their paths and do not avoid Joh
  range_m: 0.9                    # an echo this near...
  closing_m_s: 0.3                # ...closing this fast (after Joh's own motion)
  scans: 2                        # ...in this many sonar scans running (10 a second). A beam swept along a face, or onto
                                  # its edge, closes in one or two (Dodge is 80-160 s of a run, a fifth of it with nobody
                                  # within 1.5 m). With 3, team seeds 1-12: Dodge 701 s against 1332, litter removed 0.588
                                  # against 0.563 (paired +0.025, SE 0.042), the book 3 against 24, other furniture 9
                                  # against 11, but people 25 against 14: the later dodge is too late for someone walking
  near_m: 0.0                     # an echo nearer than this needs near_scans only (0: no such rule). 0.6 with scans 3 and
  near_scans: 2                   # near_scans 2, team seeds 1-12: removed 0.530 (paired -0.034, SE 0.051), people 21,
                                  # other furniture 14, the book 17
  hold_s: 1.8
flo:
  seen_hold_s: 2.5
  known_s: 30.0
  look_s: 14.0                    # the slow circle looking for Flo during a dump
  look_far_s: 4.0                 # ...when Flo was not seen within known_s: it is far off, out of the finder's range
  look_spares_litter: false       # ...and no look at all while litter is in view (Vacuum servoing on it): the circle turns it out of view (team seed 7, 118 s: an 88-particle pile 0.9 m off, never vacuumed). Off: team seeds 1-12, 900 s, removed 0.487 against 0.481 (paired +0.006, SE 0.044), piles seen made 10 against 20
  scan_rad_s: 0.5
  dump_timeout_s: 45.0
  place_wait_s: 3.0
  place_window_s: 2.0
  max_turn_rad_s: 1.0             # Flo's fastest turn (dump.turn_rate_rad_s): its heading is carried on at most this fast
  max_range_m: 2.4               # farther "sightings" of Flo are the marker finder's mistakes (it holds Flo to ~2.5 m)
  follow_m: 1.8                   # FollowFlo keeps Flo this far ahead (the marker is tracked to ~2.5 m)
  track_near_m: 1.0
  track_resend_s: 3.0
  reckon:                         # Flo's pose between sightings: its odometry (radio "flo_odo", 1 Hz) tied to Joh's
                                  # frame by its last visible spell (robots/joh/flo_reckoning.hpp)
    on: true
    spell_s: 15.0                 # the sightings this long before the last one tie the frames
    min_baseline_m: 0.4           # Flo's travel among them (the rotation is from it): a shorter spell keeps the last link
    max_age_s: 60.0               # used this long after the last sighting (seed 3: Flo 0.04, 0.2-0.3, 0.8 and 4-6 m
                                  # off 10, 30, 60 and 120 s after)
    max_gap_s: 2.5                # Flo's samples farther apart are not interpolated
    max_residual_m: 0.25          # a sighting farther from the spell's rigid fit is the finder's mistake, dropped
                                  # (the true sightings' error: 1-3 cm, report.json flo_pose_error_m)
    piles: true                   # a pile Joh did not see made is placed from Flo's reckoned pose
    rejoin: true                  # RejoinFlo follows the reckoned pose (FloReckoned); Wander only without it
    look: true                    # LookForFlo drives to the reckoned pose during a dump
pile:
  view_m: 1.4
  back_off_m_s: 0.12              # nearer than the camera's blind zone: GoToPile backs off this fast to see it
  facing_rad: 0.35
  search_s: 10.0
  search_own_time: true           # SearchPile's wait, sweep and blind pass counted on its own active time, not since it
                                  # first began (seed 5: a dodge, a servo and a cable's escape took 19 s of it, and the look
                                  # at a pile of 31 went straight to its end). Measured with vacuum.straight_m (see there)
  expire_s: 180.0
  done_m: 0.5
  done_near_m: 0.0                # litter vacuumed farther than this from an estimate the camera has not placed (within
                                  # done_m + 0.5) does not end the pile: it is looked at again (0: off). Off: with 0.25,
                                  # team seeds 1-12 (with straight_m and search_own_time) removed 0.461 against 0.483
                                  # (paired -0.021, SE 0.016), seen made and vacuumed in 180 s 11 of 17 against 14 of 18
  refine:                         # a target seen near a pile's estimate is that pile: the estimate moves to it (the report is
                                  # 0.05-0.5 m off; a dodge cut the servo short, and the blind pass missed the pile by 0.2 m)
    hits: 0                       # seen in this many frames (0: never). Off: with 3, team seeds 1-10 vacuumed 0.530 against
                                  # 0.550 (paired -0.020, SE 0.028); the wrong litter is taken for the pile often enough to
                                  # lose what the right one wins
    near_m: 0.6                   # within this of where the estimate was placed (from Flo's reckoned pose; a place)
    near_seen_m: 0.3              # ...of a pile seen made (its error: 0.03-0.33 m; team seed 1's first moved 0.47 m, to litter
                                  # by Flo, which Joh then drove over and took the pile for done)
    before_s: 5.0                 # first seen no earlier than this before the report (litter seen there before was there
                                  # before: a particle 0.47 m off a pile seen made, driven over, ended the look for the pile)
  look_back:                      # a pile just driven over is looked at again (one pass misses what lay beside the track)
    hits: 3                       # a target seen in this many frames is a pile (0: never look back)
    near_m: 0.6                   # not again within this...
    every_s: 60.0                 # ...this recently
    expire_s: 40.0                # not done by then: dropped
    view_m: 1.35                  # looked at from this far (a 45-particle pile is found in 0/12 views at 0.95 m, 12/12 at 1.35 m)
places:                           # where Joh found piles, looked at again (robots/joh/pile_places.hpp): Flo dumps again
                                  # where its Timer expired before (team runs: 13 piles at 4 places)
  on: false                       # off: Joh learnt only 1-3 places a run (a pile is seen in few frames before it is
                                  # driven over); on, team seeds 1-12 vacuumed a mean of 0.408 (min_hits 3) and 0.386
                                  # (min_hits 2) against 0.431 off; seed 11's Flo was caught among chairs both times.
                                  # 2026-12-24, with vacuum.straight_m: 0.398 against 0.476 (paired -0.079, SE 0.042)
  min_hits: 3                     # a target vacuumed that was once seen in this many frames was a pile
  merge_m: 1.0                    # a find this near a known place is that place (re-anchored there: odometry drifts)
  revisit_s: 150.0                # looked at again this long after the last find or look
  max_misses: 3                   # looks in a row that found nothing: forgotten
  expire_s: 90.0                  # a look not done by then is dropped (a miss)
radio:                            # acknowledge and retry (robots/base/reliable_radio.hpp)
  retry_s: 0.5
  max_tries: 20

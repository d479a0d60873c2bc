# flo: the controller
control_hz: 100
start_s: 0.0                      # s of its clock before Flo moves (0: as soon as its drives are up)
lockstep_settle_timeout_s: 2.0    # lockstep: longest wait for the drives' answers in a tick (then
                                  # 50 ms until they answer again: a dead drive does not stall the run)
network: networks/flo.yaml        # relative to config/
radio_odometry_s: 1.0             # Flo's odometry to Joh this often, best effort (64 bytes encoded, 72 with the
                                  # link's framing: 720 bit/s, 7.5% of a 9600 bit/s link), so that Joh can carry
                                  # Flo's position on from a sighting (0: never)
motor_bus:                        # the CANopen master (robots/motor/master)
  wheel_radius: 0.05              # m, as the sim's robot
  wheel_base: 0.34                # m
  odometry_variance_per_metre: 1.0e-4
  max_wheel_velocity: 20.0        # rad/s
whiskers:                         # as the sim's Flo (sim/world/scenario.cpp defaultRobot)
  front_x: 0.12                   # m, left_front mount along the robot
  rear_x: -0.12                   # m, left_rear
  mount_y: 0.18                   # m, both to the left of the centre
  touch_deflection: 0.02          # above this a whisker touches
  front_hit_deflection: 0.5       # a front whisker bent this far is FrontHit (less: Follow turns)
  wall_hold_s: 0.3                # ObstacleOnLeft held after the last contact
wheels:                           # the left wheel's reach beyond the body (the sim's tyres: 3 cm wide at 0.17 m)
  guard: false                    # Follow keeps the left wheel clear of what the left front whisker feels (wheel_guard.hpp)
  reach_m: 0.185                  # its outer edge from the centre
  clearance_m: 0.02               # Follow turns out so that what the left front whisker feels clears it by this
wall:                             # wall following (paper 2.1)
  set_distance_m: 0.29            # centre to wall: the brush (y to +0.30 m) reaches the wall
  speed_m_s: 0.2
  max_turn_rad_s: 1.5
  pid: {kp: 12.0, ki: 1.0, kd: 12.0, i_limit: 0.05}   # on distance error (m), rate from the filter
  filter: {q_d: 1.0e-4, q_psi: 4.0e-3, q_odo: 0.05, r_whisker: 4.0e-6, gate: 9.0,
           restart_after: 25}      # ticks with both whiskers gated out before a new wall (two legs at once are none)
brush:
  sweep_rad_s: 20.0               # > 1 rad/s lowers the brush (drive_node)
  x_m: -0.25                      # brush centre in the robot frame: where a pile is left
  y_m: 0.05
dump:
  turn_away_rad: 1.5708
  turn_back_rad: 2.3562
  speed_m_s: 0.2
  turn_rate_rad_s: 1.0
  min_travel_m: 0.55
  max_travel_m: 2.0               # without open floor by then: turn and try another line
  leg_distance_m: 2.0             # begun nearer than this to the last pole recognised along a wall (a desk over it: longer than its leg spacing): follow on first (0: off; it was, and seeds 2 and 3 drove under desks into chairs)
  clear_max_s: 20.0               # following on past legs at most this long
  give_up_s: 40.0                 # still none this long after the dump began (a corridor): keep the load, sweep on (0: never)
  lift_s: 1.2                     # held still once the brush is lifted: it spins down from 20 rad/s (the drive's ramp) and lets go of its load below 1 rad/s, 0.96 s later; turning back meanwhile left the pile 0.18 m from where Flo reports it
  sonar_clearance_m: 0.6
  front_block_m: 0.35
  ahead_left_m: 0.20              # driving out, a front-left (45 deg) sonar echo nearer than this turns on the spot too: an edge the body's front-left corner would meet (0: off; seed 4's equipment at 580 s)
seek:
  speed_m_s: 0.2
  hit_turn_s: 0.8                 # turning right on the spot after a front hit
  corner_memory_s: 4.0
  ahead_left_m: 0.20              # seeking straight, a front-left (45 deg) sonar echo nearer than this turns right on the spot: an edge between the front-left whisker and the body side, where no whisker feels (0: off). Flo alone, seeds 1-8, 600 s: the start collision with cabinet[2]'s corner gone on all (none at all with dump.ahead_left_m; the sim's sonar fan of three rays had let chair[0]'s legs through, and 2 seeds took 40 collisions)
  corner_speed_m_s: 0.12
  corner_turn_rad_s: 0.7
  inner_corner_creep_m_s: 0.03    # Follow: creeping while turning right at a front contact
  inner_corner_hold_s: 0.6        # and on turning this long after the front is free (no wall estimate meanwhile)
  leave_doors: false              # a door recognised (its open leaf, its gap) is left as an island, not gone through
  island_travel_m: 10.0           # a full left turn within this while following: furniture, leave it
  island_by_sonar: false          # leave it towards the sonar's most open side, from a quarter turn right to behind (false: a quarter turn right)
stop:
  reverse_speed_m_s: 0.06
  turn_rad_s: 0.9
  front_sonar_m: 0.12
  backout_s: 0.0                  # wedged (stuck_monitor.hpp: wheels slipping, the sonar sees no motion): back straight out this long (try 2; 0: off)
  backout_speed_m_s: 0.1
  hold_s: 0.5                     # FrontHit held this long after the hit: Stop backs off 3 cm
stuck:                            # the wedge check (robots/flo/stuck_monitor.hpp): wheels slipping while the sonar sees no motion
  window_s: 2.0                   # judged over this much time
  turn_rad: 0.8                   # turned this far by odometry while no echo changed: wedged
  travel_m: 0.3                   # driven this far by odometry while no echo ahead or behind changed: wedged
  change_m: 0.06                  # an echo that moved less has not changed (the sonar noise is 1 cm)
  graze_tol_m: 0.05               # an echo ahead within this of the beam's edge grazing the followed wall says nothing
sonar:                            # as the sim's Flo (sim/world/scenario.hpp SonarSpec)
  ring_radius_m: 0.2
  half_beam_rad: 0.175
landmarks:                        # whisker feature detectors (robots/flo/landmarks.hpp)
  wall_length_m: 1.0              # followed this far along one line: a wall
  corner_window_m: 1.5            # travel between two walls that makes a corner
  pole_nearer_m: 0.03             # a whisker this much nearer than the wall feels a pole
  pole_span_m: 0.12               # contacts spread no wider than this are a pole
  door_gap_min_m: 0.6             # a gap in one line this wide is a door
  door_gap_max_m: 1.2
  angle_tol_rad: 0.6              # around 90, 180 and 0 deg between two walls
abba:                             # the network on LCM (robots/abba/lcm)
  state_hz: 10                    # ABBA_STATE_FLO
  learnt_file: ""                 # scripts/launch gives each run its own (<out>/flo.learnt.yaml)
  save_period_s: 30               # sim or wall seconds of the unit's clock; and on stop

# The standard scenario: a cluttered laboratory of 10 m by 8 m (paper section 1): desks
# and chairs whose legs are poles, cabinets, equipment with dangling cables, a column,
# a book on the floor, a door to the corridor that opens and closes, two people walking
# their own paths, lights that dim and come back, and 400 litter particles: 250 in the
# wall zone (within 0.4 m of a wall: Flo's work) and 150 on the open floor.
# Units: metres, seconds, degrees (keys ending in _deg).
name: lab
seed: 1997
floor: [0, 0, 10, 9.6]          # the lab is y < 8; the corridor behind the door is above

physics:
  step_s: 0.001
  solver: exact                 # dWorldStep; 'quick' is dWorldQuickStep with a seeded order
  iterations: 20                # QuickStep only

walls:
  - {from: [0, 0], to: [10, 0]}
  - {from: [10, 0], to: [10, 8]}
  - {from: [10, 8], to: [8.7, 8]}     # door gap from x 7.8 to 8.7
  - {from: [7.8, 8], to: [0, 8]}
  - {from: [0, 8], to: [0, 0]}
  - {from: [6.5, 8], to: [6.5, 9.5]}  # the corridor
  - {from: [6.5, 9.5], to: [10, 9.5]}
  - {from: [10, 9.5], to: [10, 8]}

doors:
  - name: corridor
    hinge: [7.8, 8.0]
    closed_heading_deg: 0
    width: 0.9
    swing_deg: -90                    # opens into the lab
    swing_time_s: 2.5
    period_s: 90
    schedule:
      - {t: 20, open: true}
      - {t: 50, open: false}

desks:                                 # legs are poles 5 cm in from each corner
  - {center: [2.0, 7.6], size: [1.4, 0.7]}
  - {center: [3.5, 7.6], size: [1.4, 0.7]}
  - {center: [9.6, 4.0], size: [1.4, 0.7], heading_deg: 90}
  - {center: [5.0, 3.65], size: [1.4, 0.7]}
  - {center: [5.0, 4.35], size: [1.4, 0.7]}

chairs:
  - {center: [2.0, 6.9], heading_deg: 90}
  - {center: [3.6, 6.95], heading_deg: 75}
  - {center: [5.0, 2.9], heading_deg: 90}
  - {center: [5.1, 5.1], heading_deg: -80}
  - {center: [8.85, 4.1], heading_deg: 0}

cabinets:
  - {center: [1.0, 0.28], size: [0.8, 0.45]}
  - {center: [6.0, 0.28], size: [1.2, 0.45]}
  - {center: [0.28, 4.0], size: [0.45, 1.0]}

equipment:
  - center: [8.0, 1.0]
    size: [0.7, 0.6]
    height: 1.1
    cables:
      - [[8.0, 1.3], [7.6, 1.9], [7.0, 2.05]]
  - center: [1.3, 2.6]
    size: [0.5, 0.5]
    height: 0.8
    cables:
      - [[1.55, 2.6], [2.2, 2.7], [2.5, 3.2]]

poles:
  - {center: [7.5, 5.6], radius: 0.08}

books:
  - {center: [6.4, 6.3], size: [0.25, 0.18], heading_deg: 20}

people:
  - name: alice
    path: [[3, 2], [7, 2], [7, 6], [3, 6]]
    speed: 0.7
    pause_s: 2
  - name: bob
    path: [[8.3, 6.8], [8.3, 5.0], [6.0, 5.0]]
    loop: false
    speed: 0.9
    start_delay_s: 10

lighting:                              # the lights dim for a while every three minutes
  keys: [[0, 1.0], [60, 1.0], [75, 0.6], [120, 0.6], [135, 1.0]]
  period_s: 180

litter:
  wall_zone: 250
  open_floor: 150
  wall_zone_m: 0.4

robots:
  - name: flo
    kind: flo
    pose: [0.6, 1.5, 90]
    wheel_radius_mismatch: 0.004
  - name: joh
    kind: joh
    pose: [4.0, 1.0, 90]
    wheel_radius_mismatch: -0.003

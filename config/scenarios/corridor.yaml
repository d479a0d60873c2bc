# A corridor 12 m long and 2 m wide with a doorway halfway along one side, a pole, and
# a person walking up and down it. For wall following and passing people.
name: corridor
seed: 23
floor: [0, 0, 12, 3.6]
walls:
  - {from: [0, 0], to: [12, 0]}
  - {from: [12, 0], to: [12, 2]}
  - {from: [12, 2], to: [6.45, 2]}    # doorway from x 5.55 to 6.45
  - {from: [5.55, 2], to: [0, 2]}
  - {from: [0, 2], to: [0, 0]}
  - {from: [4.8, 2], to: [4.8, 3.5]}  # the room off the corridor
  - {from: [4.8, 3.5], to: [7.2, 3.5]}
  - {from: [7.2, 3.5], to: [7.2, 2]}
doors:
  - name: side
    hinge: [5.55, 2.0]
    closed_heading_deg: 0
    width: 0.9
    swing_deg: 90                     # opens into the side room
    schedule:
      - {t: 5, open: true}
      - {t: 25, open: false}
    period_s: 40
poles:
  - {center: [9.0, 0.25], radius: 0.06}
people:
  - name: carol
    path: [[11.0, 1.4], [1.0, 1.4]]
    loop: false
    speed: 0.8
    pause_s: 3
litter:
  wall_zone: 60
  open_floor: 10
robots:
  - {name: flo, kind: flo, pose: [0.6, 1.6, 0]}
  - {name: joh, kind: joh, pose: [1.0, 0.6, 0]}

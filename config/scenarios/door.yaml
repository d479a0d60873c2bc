# A room of 5 m by 4 m with one door in its east wall to a small store room; the door
# opens and closes every 20 s, so a wall follower meets a wall, then a gap.
name: door
seed: 31
floor: [0, 0, 6.6, 4]
walls:
  - {from: [0, 0], to: [5, 0]}
  - {from: [5, 0], to: [5, 1.5]}
  - {from: [5, 2.4], to: [5, 4]}      # door from y 1.5 to 2.4
  - {from: [5, 4], to: [0, 4]}
  - {from: [0, 4], to: [0, 0]}
  - {from: [5, 0], to: [6.5, 0]}      # the store room
  - {from: [6.5, 0], to: [6.5, 4]}
  - {from: [6.5, 4], to: [5, 4]}
doors:
  - name: store
    hinge: [5.0, 1.5]
    closed_heading_deg: 90
    width: 0.9
    swing_deg: -90                    # opens into the store room
    swing_time_s: 2
    period_s: 20
    schedule:
      - {t: 5, open: true}
      - {t: 15, open: false}
litter:
  wall_zone: 60
  open_floor: 20
robots:
  - {name: flo, kind: flo, pose: [1.0, 0.5, 0]}
  - {name: joh, kind: joh, pose: [2.5, 2.0, 0]}

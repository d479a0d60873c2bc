# The layout of the paper's Figure 11: four places A, B, C, D. Wall following links
# them A-B-C-D around the room; the geometric planner can go straight from A to D
# across the open floor, which the topological map only learns once that path is
# driven. A row of cabinets along the south wall between A and D breaks the wall
# there, so the short way is across the floor, not along a wall.
#   A = (0.6, 0.9)   B = (0.6, 4.4)   C = (6.4, 4.4)   D = (6.4, 0.9)
name: abcd
seed: 41
floor: [0, 0, 7, 5]
walls:
  - {from: [0, 0], to: [7, 0]}
  - {from: [7, 0], to: [7, 5]}
  - {from: [7, 5], to: [0, 5]}
  - {from: [0, 5], to: [0, 0]}
cabinets:
  - {center: [2.3, 0.35], size: [1.2, 0.6]}
  - {center: [3.5, 0.35], size: [1.2, 0.6]}
  - {center: [4.7, 0.35], size: [1.2, 0.6]}
desks:
  - {center: [3.5, 2.7], size: [1.6, 0.8]}
litter:
  wall_zone: 80
  open_floor: 30
robots:
  - {name: flo, kind: flo, pose: [0.6, 0.9, 90]}
  - {name: joh, kind: joh, pose: [6.4, 0.9, 90]}

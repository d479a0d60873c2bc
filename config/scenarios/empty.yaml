# An empty room of 5 m by 5 m with both robots and a little litter.
name: empty
seed: 11
floor: [0, 0, 5, 5]
walls:
  - {from: [0, 0], to: [5, 0]}
  - {from: [5, 0], to: [5, 5]}
  - {from: [5, 5], to: [0, 5]}
  - {from: [0, 5], to: [0, 0]}
litter:
  wall_zone: 40
  open_floor: 20
robots:
  - {name: flo, kind: flo, pose: [1.0, 1.0, 0]}
  - {name: joh, kind: joh, pose: [2.5, 2.5, 90]}

# Maes' robot that must sand a board and spray-paint itself (Maes 1990, "Situated agents
# can have goals"), translated to ABBA: a module's add list is a correlation +1, its
# delete list -1, its condition list its preconditions. Spray-painting makes the robot
# non-operational (wet paint), so the board must be sanded first. The two hands are
# modelled explicitly: LeftEmpty and RightEmpty, and one pick-up module per hand. (With a
# single HandEmpty condition the world deadlocks: see one_handed_robot.yaml.)
params: {pi: 20, theta: 45, phi: 20, gamma: 70, delta: 50, T: 0.5, R: 0.1, prior_strength: 10}
fds:
  - {name: Operational, init: 1}
  - {name: LeftEmpty, init: 1}
  - {name: RightEmpty, init: 1}
  - {name: BoardSomewhere, init: 1}
  - {name: SanderSomewhere, init: 1}
  - {name: SprayerSomewhere, init: 1}
  - {name: BoardInHand}
  - {name: SanderInHand}
  - {name: SprayerInHand}
  - {name: BoardInVise}
  - {name: BoardSanded}
  - {name: SelfPainted}
cms:
  - name: PickUpBoardLeft
    pre: [LeftEmpty, BoardSomewhere]
    corr: {BoardInHand: 1, LeftEmpty: -1, BoardSomewhere: -1}
    effects: {BoardInHand: 1, LeftEmpty: 0, BoardSomewhere: 0}
  - name: PickUpSanderRight
    pre: [RightEmpty, SanderSomewhere]
    corr: {SanderInHand: 1, RightEmpty: -1, SanderSomewhere: -1}
    effects: {SanderInHand: 1, RightEmpty: 0, SanderSomewhere: 0}
  - name: PickUpSprayerLeft
    pre: [LeftEmpty, SprayerSomewhere]
    corr: {SprayerInHand: 1, LeftEmpty: -1, SprayerSomewhere: -1}
    effects: {SprayerInHand: 1, LeftEmpty: 0, SprayerSomewhere: 0}
  - name: PickUpSprayerRight
    pre: [RightEmpty, SprayerSomewhere]
    corr: {SprayerInHand: 1, RightEmpty: -1, SprayerSomewhere: -1}
    effects: {SprayerInHand: 1, RightEmpty: 0, SprayerSomewhere: 0}
  - name: PutDownBoardLeft
    pre: [BoardInHand]
    corr: {BoardSomewhere: 1, LeftEmpty: 1, BoardInHand: -1}
    effects: {BoardSomewhere: 1, LeftEmpty: 1, BoardInHand: 0}
  - name: PutDownSanderRight
    pre: [SanderInHand]
    corr: {SanderSomewhere: 1, RightEmpty: 1, SanderInHand: -1}
    effects: {SanderSomewhere: 1, RightEmpty: 1, SanderInHand: 0}
  - name: PlaceBoardInVise
    pre: [BoardInHand]
    corr: {BoardInVise: 1, LeftEmpty: 1, BoardInHand: -1}
    effects: {BoardInVise: 1, LeftEmpty: 1, BoardInHand: 0}
  - name: SandBoardInHand
    pre: [Operational, BoardInHand, SanderInHand]
    corr: {BoardSanded: 1}
    effects: {BoardSanded: 1}
  - name: SandBoardInVise
    pre: [Operational, BoardInVise, SanderInHand]
    corr: {BoardSanded: 1}
    effects: {BoardSanded: 1}
  - name: SprayPaintSelf
    pre: [Operational, SprayerInHand]
    corr: {SelfPainted: 1, Operational: -1}
    effects: {SelfPainted: 1, Operational: 0}
goals:
  - {cond: BoardSanded, kind: once}
  - {cond: SelfPainted, kind: once}
markers: []

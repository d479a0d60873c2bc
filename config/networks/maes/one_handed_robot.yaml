# The same task with a single HandEmpty condition for one hand (the known limit): every
# pick-up module deletes HandEmpty, a precondition of every other pick-up module, so the
# pick-up modules are all conflictors of each other, and their mutual inhibition (ABBA
# rule 6; only the stronger of two mutual conflictors inhibits) keeps the plan from
# getting going. tests/robots/abba checks that neither goal is reached.
params: {pi: 20, theta: 45, phi: 20, gamma: 70, delta: 50, T: 0.5, R: 0.1, prior_strength: 10}
fds:
  - {name: Operational, init: 1}
  - {name: HandEmpty, init: 1}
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
  - name: PickUpBoard
    pre: [HandEmpty, BoardSomewhere]
    corr: {BoardInHand: 1, HandEmpty: -1, BoardSomewhere: -1}
    effects: {BoardInHand: 1, HandEmpty: 0, BoardSomewhere: 0}
  - name: PickUpSander
    pre: [HandEmpty, SanderSomewhere]
    corr: {SanderInHand: 1, HandEmpty: -1, SanderSomewhere: -1}
    effects: {SanderInHand: 1, HandEmpty: 0, SanderSomewhere: 0}
  - name: PickUpSprayer
    pre: [HandEmpty, SprayerSomewhere]
    corr: {SprayerInHand: 1, HandEmpty: -1, SprayerSomewhere: -1}
    effects: {SprayerInHand: 1, HandEmpty: 0, SprayerSomewhere: 0}
  - name: PutDownBoard
    pre: [BoardInHand]
    corr: {BoardSomewhere: 1, HandEmpty: 1, BoardInHand: -1}
    effects: {BoardSomewhere: 1, HandEmpty: 1, BoardInHand: 0}
  - name: PutDownSander
    pre: [SanderInHand]
    corr: {SanderSomewhere: 1, HandEmpty: 1, SanderInHand: -1}
    effects: {SanderSomewhere: 1, HandEmpty: 1, SanderInHand: 0}
  - name: PutDownSprayer
    pre: [SprayerInHand]
    corr: {SprayerSomewhere: 1, HandEmpty: 1, SprayerInHand: -1}
    effects: {SprayerSomewhere: 1, HandEmpty: 1, SprayerInHand: 0}
  - name: PlaceBoardInVise
    pre: [BoardInHand]
    corr: {BoardInVise: 1, HandEmpty: 1, BoardInHand: -1}
    effects: {BoardInVise: 1, HandEmpty: 1, BoardInHand: 0}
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

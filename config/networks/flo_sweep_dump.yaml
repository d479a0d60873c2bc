# Flo's sweep-and-dump network, the paper's Figure 8 (section 3.2, "Example").
# Flo Follows the wall on its left (sweeping litter) until the fixed-period Timer expires,
# then DumpLitter leaves the pile, which drives it away from the wall; ReverseTurn brings
# it back to a wall. Stop is the hard-wired reflex on FrontHit (its correlation with
# FrontHit is fixed); every other CM needs !FrontHit. The top-level goal is Cleaning, a
# condition nothing ever makes true (cleaning never ends), so it keeps injecting
# activation into the CMs that further it.
# Derived links (Figure 9): Follow is a successor of ReverseTurn (ObstacleOnLeft);
# Follow and DumpLitter feed each other forward (Timer / !Timer); DumpLitter undoes
# Follow's ObstacleOnLeft, so Follow inhibits it (a conflictor link DumpLitter -> Follow).
params: {pi: 20, theta: 45, phi: 20, gamma: 70, delta: 50, T: 0.5, R: 0.1, prior_strength: 10, tick_s: 0.1}
fds:
  - {name: ObstacleOnLeft, init: 1.0}   # the left whiskers touch a wall
  - {name: FrontHit, init: 0.0}         # a front whisker is deflected
  - {name: Timer, type: timer, period_s: 5}
  - {name: Cleaning, init: 0.0}
cms:
  - name: Follow
    pre: [ObstacleOnLeft, "!FrontHit", "!Timer"]
    corr: {Timer: 0.8, Cleaning: 0.5}
  - name: DumpLitter
    pre: [Timer, "!FrontHit"]
    corr: {Timer: -1.0, ObstacleOnLeft: -0.8, Cleaning: 0.5}
    effects: {Timer: 0.0, ObstacleOnLeft: 0.0}   # restarts the timer, leaves the wall
    duration: 10
  - name: ReverseTurn
    pre: ["!ObstacleOnLeft", "!FrontHit"]
    corr: {ObstacleOnLeft: 0.9}
    effects: {ObstacleOnLeft: 1.0}
    duration: 5
  - name: Stop
    pre: [FrontHit]
    corr: {FrontHit: -0.9}
    fixed: [FrontHit]
    effects: {FrontHit: 0.0}   # in the scripted world the obstacle clears while stopped
    duration: 3
goals:
  - {cond: Cleaning, kind: permanent}
markers: []

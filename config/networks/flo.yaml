# Flo's sweep-and-dump network on the robot, grown from Figure 8 (paper section 3.2):
# the same FDs, CMs, preconditions and designer's correlations as flo_sweep_dump.yaml,
# with node types that read the whiskers and sonar and command the motor bus
# (robots/flo/behaviours.hpp).
# - Follow (brush down, PID on the Kalman wall estimate) sweeps until Timer expires.
# - DumpLitter turns away from the wall, drives out to open floor (sonar clear), lifts the
#   brush to leave the pile, turns back and restarts Timer.
# - ReverseTurn finds a wall: arcs left round a wall's end, or drives straight. Grown from
#   Figure 8: it also needs !Timer, so that once the Timer expires it cannot take over from
#   DumpLitter when the wall is left behind (DumpLitter is then its predecessor via !Timer).
# - Stop is the reflex on FrontHit (backs off turning right); its correlation is fixed.
# - Cleaning is the permanent goal; nothing makes it true, so its links are fixed for every
#   CM (learning would drive them to -1: "remained false" each time, and the permanent goal
#   would then inhibit the CMs that serve it).
# Deterministic: one tick per control tick (tick_s = 1/control_hz), steps_per_tick
# spreading steps each, so lockstep runs repeat.
params: {pi: 20, theta: 45, phi: 20, gamma: 70, delta: 20, T: 0.5, R: 0.1, prior_strength: 10,
         tick_s: 0.01, steps_per_tick: 4}
fds:
  - {name: ObstacleOnLeft, type: flo_left_wall}
  - {name: FrontHit, type: flo_front_hit}
  - {name: Timer, type: timer, period_s: 45}
  - {name: Cleaning, init: 0.0}
cms:
  - name: Follow
    type: flo_follow
    pre: [ObstacleOnLeft, "!FrontHit", "!Timer"]
    corr: {Timer: 0.8, Cleaning: 0.5}
    fixed: [Cleaning]
  - name: DumpLitter
    type: flo_dump
    timer: Timer
    pre: [Timer, "!FrontHit"]
    corr: {Timer: -1.0, ObstacleOnLeft: -0.8, Cleaning: 0.5}
    fixed: [Cleaning]
  - name: ReverseTurn
    type: flo_reverse_turn
    pre: ["!ObstacleOnLeft", "!FrontHit", "!Timer"]
    corr: {ObstacleOnLeft: 0.9, Cleaning: 0.0}
    fixed: [Cleaning]
  - name: Stop
    type: flo_stop
    pre: [FrontHit]
    corr: {FrontHit: -0.9, Cleaning: 0.0}
    fixed: [FrontHit, Cleaning]
goals:
  - {cond: Cleaning, kind: permanent}
markers: []

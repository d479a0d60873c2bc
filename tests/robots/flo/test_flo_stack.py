"""Flo's whole stack (sim, drive_flo over Flo's CAN bus, unix_host, flo) in lockstep through
scripts/launch on the standard lab, measured against the sim's truth (report.json, whose
figures the sim computes from its world: sim/world/flo_meter.hpp) and run.lcmlog.
FLO_CAN picks the bus (udpmc: inside scripts/netns-run; vcan: scripts/launch runs the set
on a kernel CAN stack, in user-mode Linux where this kernel has none), FLO_DURATION the
simulated seconds (the sweeping figure needs the issue's 10 minutes)."""
import bisect
import math
import os
import struct

import flo_run

CAN = os.environ.get("FLO_CAN", "udpmc")
DURATION = float(os.environ.get("FLO_DURATION", "600"))


def test_flo_stack(tmp_path):
    out = str(tmp_path / "run")
    # On vcan the set runs in user-mode Linux on one CPU: 347-390 s for these 600 sim s on
    # this machine, 852 s on 2026-12-21, when the same benchmarks ran 1.5-2.5x slower, and the
    # whole test 1160 s in a fresh clone's suite on 2026-12-22 (1.36x short of the then 1500 s).
    rep = flo_run.launch(out, DURATION, can=CAN, extra=["--lockstep"], timeout=2400)
    for name, p in rep["processes"].items():
        assert p["exit_status"] == 0 and not p["deaths"], (name, p)
    assert abs(rep["sim_seconds"] - DURATION) < 1e-6
    if CAN == "vcan":
        assert "motor bus on socketcan:vcan0" in open(os.path.join(out, "logs", "flo.log")).read()
    flo = rep["robots"]["flo"]
    lm = flo["landmarks"]
    lit = rep["litter"]
    piles = rep["piles"]
    swept = lit["wall_zone_swept"] / lit["wall_zone_initial"]
    print(f"\n[flo {CAN} {DURATION:g} s] wall distance RMS {flo['wall_distance_rms_m']:.4f} m over "
          f"{flo['wall_samples']} samples; wall-zone litter in piles {lit['wall_zone_swept']}/{lit['wall_zone_initial']} "
          f"({100 * swept:.1f}%); piles (count, wall distance m) "
          + ", ".join(f"({p['count']}, {p['wall_distance_m']:.2f})" for p in piles)
          + f"; landmarks reported {lm['reported']} true {lm['true']} passed {lm['passed']} passed+reported "
          f"{lm['passed_reported']} (precision {lm['precision']}, recall {lm['recall']}); "
          f"collisions {flo['collisions']}")
    for kind, k in lm["by_kind"].items():
        print(f"  {kind:12s} {k}")

    # Wall following along straight walls, against truth: 2 cm RMS or better.
    assert flo["wall_set_distance_m"] == flo_run.FLO_CFG["wall"]["set_distance_m"]
    # (a shorter run, FLO_DURATION below 600, is about the bus: 5 s of straight wall is enough)
    assert flo["wall_samples"] >= 100 * (30 if DURATION >= 600 else 5), "too little straight-wall following"
    assert flo["wall_distance_rms_m"] <= 0.02

    # Piles, all Flo's, on open floor where Joh can vacuum.
    assert piles, "no pile"
    for p in piles:
        assert p["by"] == "flo" and p["count"] >= 1, p
        assert p["wall_distance_m"] >= 0.4, p
    # The issue asks 80% of the wall-zone litter in piles within 10 minutes. The run repeats to
    # the bit (lockstep, seed 1): 98% here, and 98% on seeds 2 and 3 too since a dump begun
    # within 2 m of a desk leg follows on past the desk first (dump.leg_distance_m).
    if DURATION >= 600:
        assert swept >= 0.8, f"only {100 * swept:.1f}% of the wall-zone litter in piles"

    # Landmarks against truth: the issue asks 90% precision and 80% recall. The 10 minutes
    # reach 0.98 and 0.83 (63 of 64 reports real, 24 of the 29 passed reported) on seeds 1, 2
    # and 3, on udpmc and on vcan alike. A shorter run passes few landmarks, so there the
    # bounds only catch a regression.
    assert lm["reported"] >= 5 and lm["passed"] >= 5
    long_run = DURATION >= 600
    assert lm["precision"] >= (0.9 if long_run else 0.75)
    assert lm["recall"] >= (0.8 if long_run else 0.4)

    # Collisions (body or tyres against anything but the floor and cables), each named with
    # what was touched: none, as the issue asks. Seeds 1-3 had one at 9.4 s, before Flo had
    # found a wall: driving north from its start its body's front left corner met the corner
    # of the cabinet at (0.28, 4.0), between the front left whisker (0.10 m left of the centre)
    # and the body's side (0.18 m), where no whisker feels; the front-left sonar's echo now
    # turns it away (seek.ahead_left_m, dump.ahead_left_m). Flo alone, seeds 1-8: none on any.
    events = [e for e in rep["collision_events"] if e["robot"] == "flo"]
    assert len(events) == flo["collisions"]
    assert all(e["with"] and e["part"] in ("chassis", "left wheel", "right wheel") for e in events)
    assert not events, events

    # Learning: the correlations keep Figure 8's signs (the learnt file is saved on stop).
    w = flo_run.learnt_correlations(os.path.join(out, "flo.learnt.yaml"))
    # Figure 8's Follow->Timer is positive: corr = (2Bt - Rf)/2N is positive when more than a
    # third of the Follow episodes end at the Timer. Follow now rounds inner corners itself
    # (an echo ahead is a hit only where no front whisker feels the wall), so 13 of seed 1's
    # 23 end there (+0.13 learnt; it was -0.19 when 18 of 37 ended at a Stop). In a shorter
    # run it has had few episodes: there it must be learnt (moved from the designer's 0.8).
    if long_run:
        assert w[("Follow", "Timer")] > 0
    else:
        assert -0.6 < w[("Follow", "Timer")] < 0.75
    assert w[("DumpLitter", "Timer")] < 0
    assert w[("DumpLitter", "ObstacleOnLeft")] < 0
    assert w[("ReverseTurn", "ObstacleOnLeft")] > 0
    assert w[("Stop", "FrontHit")] < 0

    # Announcements for Joh: dump_start when a dump begins, then "pile" (12 bytes); and Flo's
    # odometry each second, best effort (seq -1), as its motor master has it.
    cl = flo_run.types()
    kinds, reports, odo_sent, odo = [], {}, [], {}
    for ch, m in flo_run.events(out, {"RADIO_TX_FLO": cl.radio_t, "ODOMETRY_FLO": cl.odometry_t}):
        if ch == "ODOMETRY_FLO":
            odo[m.utime] = (m.pose.x, m.pose.y, m.pose.theta)
            continue
        assert (m.src, m.dst) == ("flo", "joh")
        if m.seq == -1:
            assert m.kind == "flo_odo" and m.size == 12 and len(m.payload) == 12
            odo_sent.append((m.utime, struct.unpack("<fff", bytes(m.payload))))
            continue
        if m.kind == "pile":
            assert m.size == 12 and len(m.payload) == 12
            reports[m.seq] = (m.utime * 1e-6, struct.unpack("<fff", bytes(m.payload)))  # retries share a seq
        kinds.append(m.kind)
    assert kinds.count("dump_start") >= 1 and kinds.count("pile") >= 1
    assert kinds[0] == "dump_start"
    # One a second (radio_odometry_s) from when the motors are up, each Flo's odometry of that
    # tick to float32 precision.
    assert DURATION - 3 <= len(odo_sent) <= DURATION + 1, len(odo_sent)
    assert all(b - a == 1_000_000 for (a, _), (b, _) in zip(odo_sent, odo_sent[1:]))
    for ut, (x, y, th) in odo_sent:
        ox, oy, oth = odo[ut]
        assert abs(x - ox) < 1e-4 and abs(y - oy) < 1e-4 and abs(th - oth) < 1e-5, (ut, x, y, th, odo[ut])
    # Where Flo says each pile is (relative to itself when it sends the report), against the
    # truth: within 5 cm of a true pile (2 cm measured). Flo holds still while the brush spins
    # down and lets go (dump.lift_s); turning back meanwhile had put the piles 0.19 m off.
    track = flo_run.flo_truth(out)
    times = [p[0] for p in track]
    for t, (rx, ry, _age) in reports.values():
        _, fx, fy, th = track[min(bisect.bisect_left(times, t), len(track) - 1)]
        wx, wy = fx + math.cos(th) * rx - math.sin(th) * ry, fy + math.sin(th) * rx + math.cos(th) * ry
        err = min(math.hypot(wx - p["x"], wy - p["y"]) for p in piles)
        assert err < 0.05, (t, rx, ry, err)

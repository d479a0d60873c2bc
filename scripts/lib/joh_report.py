"""report.json's robots.joh figures, measured against the sim's truth from run.lcmlog and
sim_metrics.json (paper section 2: Flo announces piles, Joh places and vacuums them).

- piles_announced: distinct "pile" messages Flo sent (RADIO_TX_FLO; retries counted once).
- piles_seen_made: piles Joh placed in its odometry frame because it saw Flo when the
  report came (JOH_PILE_ESTIMATE).
- pile_position_error_m: each estimate (Joh's body frame at its utime) put into the world
  with Joh's true pose then, against the nearest true pile Flo left just before the report
  (PILE_BEFORE_REPORT_S); piles_seen_made_without_pile: estimates of a report that left no
  pile in the sim (too little litter in the brush), not measured.
- piles_reckoned, reckoned_pile_position_error_m, reckoned_piles_vacuumed_in_180s: the same
  for the piles Joh placed from Flo's reckoned pose (its odometry since Joh last saw it,
  JOH_PILE_RECKONED), which are not among the piles seen made.
- piles_vacuumed: Flo's true piles of which at least 80% of the particles were vacuumed;
  seen_piles_vacuumed_in_180s: of the piles Joh saw made, those vacuumed within 180 s of
  the report.
- flo_pose_error_m: the vision server's Flo position relative to Joh (VISION_FLO, visible,
  within Joh's flo.max_range_m: the sightings Joh uses; flo_pose_error_all_m: all of them)
  against the truth at the frame's time (interpolated), median and 95th percentile; and
  flo_heading_error_deg, the server's heading of Flo against the truth (flo_heading_error_checked_deg:
  of the sightings whose heading the server read from the marker's pattern). flo_false_sightings:
  those of Joh's sightings more than 0.5 m off Flo; flo_pose_error_true_m: the error of the rest.
- flo_distance_at_dumps_m: how far Joh truly was from Flo when Flo announced each dump
  ("dump_start", retries counted once), median, min and max, and how many of them were within
  flo.max_range_m (where the marker finder can see Flo at all): the section 2 experiment can
  begin only there.
- bumps: presses of Joh's bumper (BUMP_JOH rising edges more than 1 s after the last press).
- time_by_cm_s: where Joh's time goes, seconds per active CM (ABBA_STATE_JOH at 10 Hz, ""
  when none); fd_true_fraction: the share of those states in which each FD was above 0.5
  (e.g. how often LitterInView or FloInView held).
- vacuumed_by_cm: which of Joh's behaviours did the vacuuming. Each particle vacuumed between
  two litter samples (SIM_LITTER, 2 Hz) is put to the CM active at the later one, and counted
  as from_piles (it lay in one of Flo's piles) or loose (on the floor, or in Flo's brush).
"""
import bisect
import json
import math
import os
import sys

IN_PILE, VACUUMED = 2, 3   # sim_litter_t's states


# Flo's pile appears in the sim about 3 s before its report, and its dumps are 50 s or more
# apart: a pile left up to this long before a report is that report's.
PILE_BEFORE_REPORT_S = 20.0


def _placed(estimates, piles, truth):
    """Each estimate's error against the nearest true pile Flo left up to
    PILE_BEFORE_REPORT_S before its report, how many of those piles were vacuumed within
    180 s of the report, and how many estimates had no pile behind them (Flo's brush held
    too little for one: nothing to measure them against)."""
    errs, in_time, no_pile = [], 0, 0
    for ut, bx, by, t_report in estimates:
        j = _interp(truth["joh"], ut)
        cands = [p for p in piles if t_report - PILE_BEFORE_REPORT_S <= p["t"] <= t_report + 0.5]
        if not j:
            continue
        if not cands:
            no_pile += 1
            continue
        wx, wy = _world(j, bx, by)
        best = min(cands, key=lambda p: math.hypot(p["x"] - wx, p["y"] - wy))
        errs.append(math.hypot(best["x"] - wx, best["y"] - wy))
        if best["vacuumed_t"] is not None and best["vacuumed_t"] - t_report <= 180.0:
            in_time += 1
    return errs, in_time, no_pile


def _pct(xs, q):
    if not xs:
        return None
    s = sorted(xs)
    k = (len(s) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def _interp(track, t):
    """track: sorted [(utime, (x, y, th))]; pose at t, or None outside."""
    ts = [a for a, _ in track]
    i = bisect.bisect_left(ts, t)
    if i == 0 or i >= len(ts):
        if i < len(ts) and ts[i] == t:
            return track[i][1]
        return None
    (t0, p0), (t1, p1) = track[i - 1], track[i]
    f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
    dth = math.remainder(p1[2] - p0[2], 2 * math.pi)
    return (p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1]), p0[2] + f * dth)


def _local(a, x, y):
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = x - a[0], y - a[1]
    return c * dx + s * dy, -s * dx + c * dy


def _world(a, x, y):
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * x - s * y, a[1] + s * x + c * y


def _joh_flo_range(config_dir):
    try:
        import yaml
        with open(os.path.join(config_dir, "joh.yaml")) as f:
            return float(yaml.safe_load(f)["flo"]["max_range_m"])
    except Exception:  # noqa: BLE001
        return float("inf")


def _vacuumed_by_cm(states, litter):
    times = [s[0] for s in states]
    by = {}
    litter = sorted(litter, key=lambda sample: sample[0])
    for (_, _, _, before), (ut, _, _, after) in zip(litter, litter[1:]):
        i = bisect.bisect_right(times, ut) - 1
        cm = states[i][1] if i >= 0 else ""
        for was, now in zip(before, after):
            if now == VACUUMED and was != VACUUMED:
                c = by.setdefault(cm, {"from_piles": 0, "loose": 0})
                c["from_piles" if was == IN_PILE else "loose"] += 1
    return dict(sorted(by.items(), key=lambda kv: -(kv[1]["from_piles"] + kv[1]["loose"])))


def analyse(out, build_dir):
    sys.path.insert(0, os.path.join(build_dir, "lcmtypes/python"))
    import lcm
    from cleaning import (abba_state_t, bump_t, flo_pose_t, odometry_t, radio_t,  # noqa: E402
                          sim_litter_t, sim_truth_t)
    truth = {"flo": [], "joh": []}
    flo_obs, estimates, reckoned, litter = [], [], [], []
    announced, pressed, bumps, last_press = set(), False, 0, -1e18
    dumps = {}   # seq -> utime of Flo's "dump_start" (a retry keeps both)
    states = []   # (utime, active CM, {fd: confidence})
    log = lcm.EventLog(os.path.join(out, "run.lcmlog"), "r")
    for ev in log:
        ch = ev.channel
        if ch == "SIM_TRUTH":
            m = sim_truth_t.decode(ev.data)
            for r in m.robots:
                if r.name in truth:
                    truth[r.name].append((m.utime, (r.pose.x, r.pose.y, r.pose.theta)))
        elif ch == "VISION_FLO":
            m = flo_pose_t.decode(ev.data)
            if m.visible:
                flo_obs.append((m.utime, m.x, m.y, m.heading, m.heading_checked))
        elif ch in ("JOH_PILE_ESTIMATE", "JOH_PILE_RECKONED"):
            m = odometry_t.decode(ev.data)
            (estimates if ch == "JOH_PILE_ESTIMATE" else reckoned).append((m.utime, m.pose.x, m.pose.y, m.v))
        elif ch == "RADIO_TX_FLO":
            m = radio_t.decode(ev.data)
            if m.kind == "pile":
                announced.add((m.seq, m.utime))
            elif m.kind == "dump_start":
                dumps.setdefault(m.seq, m.utime)
        elif ch == "BUMP_JOH":
            m = bump_t.decode(ev.data)
            if m.pressed and not pressed and m.utime - last_press > 1e6:
                bumps += 1
            if m.pressed:
                last_press = m.utime
            pressed = m.pressed
        elif ch == "ABBA_STATE_JOH":
            m = abba_state_t.decode(ev.data)
            states.append((m.utime, m.active, dict(zip(m.fd, m.confidence))))
        elif ch == "SIM_LITTER":
            m = sim_litter_t.decode(ev.data)
            litter.append((m.utime, m.x, m.y, m.state))
    log.close()
    for v in truth.values():
        v.sort()
    res = {"piles_announced": len(announced), "piles_seen_made": len(estimates), "bumps": bumps}
    # Each state holds until the next one.
    states.sort(key=lambda s: s[0])
    by_cm = {}
    for (t0, a, _), (t1, _, _) in zip(states, states[1:]):
        by_cm[a] = by_cm.get(a, 0.0) + (t1 - t0) * 1e-6
    res["time_by_cm_s"] = {k: round(v, 1) for k, v in sorted(by_cm.items(), key=lambda kv: -kv[1])}
    fds = states[0][2].keys() if states else []
    res["fd_true_fraction"] = {f: round(sum(1 for s in states if s[2].get(f, 0) > 0.5) / len(states), 3) for f in fds}
    res["vacuumed_by_cm"] = _vacuumed_by_cm(states, litter)

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    max_range = _joh_flo_range(os.environ.get("CLEANING_CONFIG_DIR", os.path.join(root, "config")))
    errs, all_errs, herrs, checked_herrs = [], [], [], []
    for t, x, y, h, checked in flo_obs:
        j, f = _interp(truth["joh"], t), _interp(truth["flo"], t)
        if j and f:
            tx, ty = _local(j, f[0], f[1])
            e = math.hypot(x - tx, y - ty)
            all_errs.append(e)
            if math.hypot(x, y) <= max_range:   # the sightings Joh uses (flo.max_range_m)
                errs.append(e)
                herrs.append(abs(math.degrees(math.remainder(h - (f[2] - j[2]), 2 * math.pi))))
                if checked:
                    checked_herrs.append(herrs[-1])
    res["flo_pose_error_m"] = {"median": _pct(errs, 0.5), "p95": _pct(errs, 0.95), "samples": len(errs)}
    dists = []
    for ut in sorted(dumps.values()):
        j, f = _interp(truth["joh"], ut), _interp(truth["flo"], ut)
        if j and f:
            dists.append(math.hypot(f[0] - j[0], f[1] - j[1]))
    res["flo_distance_at_dumps_m"] = {"median": _pct(dists, 0.5), "min": min(dists, default=None),
                                      "max": max(dists, default=None), "samples": len(dists),
                                      "within_finder_range": sum(1 for d in dists if d <= max_range)}
    # The finder's mistakes within that range (more than 0.5 m off Flo: a desk's or a chair's
    # pattern taken for the marker), and the accuracy of the sightings that were Flo.
    good = [e for e in errs if e <= 0.5]
    res["flo_false_sightings"] = len(errs) - len(good)
    res["flo_pose_error_true_m"] = {"median": _pct(good, 0.5), "p95": _pct(good, 0.95), "samples": len(good)}
    # Every visible pose the server sent, the finder's mistakes beyond Joh's range included.
    res["flo_pose_error_all_m"] = {"median": _pct(all_errs, 0.5), "p95": _pct(all_errs, 0.95), "samples": len(all_errs)}
    # The vision server's heading of Flo as it comes (Joh resolves its 90-degree turns).
    res["flo_heading_error_deg"] = {"median": _pct(herrs, 0.5), "p95": _pct(herrs, 0.95)}
    # Those the server read from the marker's pattern (heading_checked).
    res["flo_heading_error_checked_deg"] = {"median": _pct(checked_herrs, 0.5), "p95": _pct(checked_herrs, 0.95),
                                            "samples": len(checked_herrs)}

    piles = []
    sm = os.path.join(out, "sim_metrics.json")
    if os.path.exists(sm):
        with open(sm) as f:
            piles = [p for p in json.load(f).get("piles", []) if p.get("by") == "flo"]
    # Each true pile's particles (in the pile in the first litter sample after it was left)
    # and when 80% of them had been vacuumed.
    for p in piles:
        p["members"], p["vacuumed_t"] = None, None
        for ut, xs, ys, st in litter:
            if ut * 1e-6 < p["t"]:
                continue
            if p["members"] is None:
                p["members"] = [i for i in range(len(xs)) if st[i] == 2 and math.hypot(xs[i] - p["x"], ys[i] - p["y"]) < 0.3]
                if not p["members"]:
                    break
            gone = sum(1 for i in p["members"] if st[i] == 3)
            if gone >= 0.8 * len(p["members"]):
                p["vacuumed_t"] = ut * 1e-6
                break
    res["piles_vacuumed"] = sum(1 for p in piles if p["vacuumed_t"] is not None)

    perrs, seen_in_time, seen_no_pile = _placed(estimates, piles, truth)
    res["pile_position_error_m"] = {"median": _pct(perrs, 0.5), "max": max(perrs) if perrs else None,
                                    "samples": perrs}
    res["seen_piles_vacuumed_in_180s"] = seen_in_time
    res["piles_seen_made_without_pile"] = seen_no_pile
    rerrs, reckoned_in_time, _ = _placed(reckoned, piles, truth)
    res["piles_reckoned"] = len(reckoned)
    res["reckoned_pile_position_error_m"] = {"median": _pct(rerrs, 0.5), "max": max(rerrs) if rerrs else None,
                                             "samples": rerrs}
    res["reckoned_piles_vacuumed_in_180s"] = reckoned_in_time
    return res

"""scripts/lib/joh_report.py on a run written by hand: a run.lcmlog and sim_metrics.json whose
every figure is known, so that each of report.json's robots.joh figures is checked against the
number it must be."""
import json
import math
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BUILD = os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(ROOT, "scripts/lib"))
sys.path.insert(0, os.path.join(BUILD, "lcmtypes/python"))
import joh_report  # noqa: E402
import lcm  # noqa: E402
from cleaning import (abba_state_t, bump_t, flo_pose_t, named_pose_t, odometry_t, pose2d_t,  # noqa: E402
                      radio_t, sim_litter_t, sim_truth_t)

S = 1_000_000  # us


def pose(x, y, th):
    p = pose2d_t()
    p.x, p.y, p.theta = x, y, th
    return p


def truth(t, joh, flo):
    m = sim_truth_t()
    m.utime = t
    for name, p in (("joh", joh), ("flo", flo)):
        r = named_pose_t()
        r.name, r.pose = name, pose(*p)
        m.robots.append(r)
    m.n_robots = len(m.robots)
    return m


def sighting(t, x, y, heading=0.0, checked=False):
    m = flo_pose_t()
    m.utime, m.visible, m.x, m.y, m.heading, m.heading_checked = t, True, x, y, heading, checked
    return m


def radio(t, seq, kind):
    m = radio_t()
    m.utime, m.src, m.dst, m.seq, m.kind = t, "flo", "joh", seq, kind
    m.payload = b""
    return m


def bump(t, pressed):
    m = bump_t()
    m.utime, m.robot, m.pressed = t, "joh", pressed
    return m


def state(t, active, litter_in_view):
    m = abba_state_t()
    m.utime, m.robot, m.active = t, "joh", active
    m.fd, m.confidence = ["LitterInView"], [litter_in_view]
    m.n_fd = 1
    return m


def estimate(t, bx, by, t_report):
    m = odometry_t()
    m.utime, m.robot, m.pose, m.v = t, "joh", pose(bx, by, 0.0), t_report
    return m


def litter(t, states):
    # Five particles: 0-2 in the pile at (2, 1), 3-4 on the floor far from it.
    m = sim_litter_t()
    m.utime = t
    m.x = [2.0, 2.02, 1.98, 5.0, 6.0]
    m.y = [1.0, 1.01, 0.99, 5.0, 6.0]
    m.state = states
    m.wall_zone = [False] * 5
    m.n = 5
    return m


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    log = lcm.EventLog(str(out / "run.lcmlog"), "w", overwrite=True)
    events = []
    # Joh stands at (1, 1) facing +x; Flo stands at (3, 1) until 20 s, then at (1, 3), and
    # from 32 s (to 65 s) at (1, 4.5).
    for k in range(0, 66):
        t = k * S
        flo = (3.0, 1.0, 0.5) if t <= 20 * S else (1.0, 3.0, 0.5) if t < 32 * S else (1.0, 4.5, 0.5)
        events.append((t, "SIM_TRUTH", truth(t, (1.0, 1.0, 0.0), flo)))
    # Sightings (Joh's frame): Flo 2 m ahead, seen 0.03 m off and with its heading 0.1 rad
    # off; one 0.8 m off (a chair taken for Flo); one beyond flo.max_range_m (not Joh's).
    events.append((5 * S, "VISION_FLO", sighting(5 * S, 2.03, 0.0, 0.6, checked=True)))
    events.append((6 * S, "VISION_FLO", sighting(6 * S, 2.0, 0.8, 0.5)))
    events.append((7 * S, "VISION_FLO", sighting(7 * S, 2.9, 0.0, 0.5)))
    # Two piles announced, the first sent twice (a retry keeps its seq and utime).
    events.append((10 * S, "RADIO_TX_FLO", radio(10 * S, 1, "dump_start")))
    events.append((12 * S, "RADIO_TX_FLO", radio(12 * S, 2, "pile")))
    events.append((12 * S + 1, "RADIO_TX_FLO", radio(12 * S, 2, "pile")))
    events.append((30 * S, "RADIO_TX_FLO", radio(30 * S, 3, "pile")))
    # A second dump begun at 35 s, 3.5 m from Joh (beyond the finder's 2.4 m), sent twice.
    events.append((35 * S, "RADIO_TX_FLO", radio(35 * S, 4, "dump_start")))
    events.append((35 * S + 1, "RADIO_TX_FLO", radio(35 * S, 4, "dump_start")))
    # A third report (at 60 s) that left no pile (the sim has none after 11.5 s): Joh saw
    # Flo and placed it at 61 s; it is not measured against the pile of 48.5 s before.
    events.append((60 * S, "RADIO_TX_FLO", radio(60 * S, 5, "pile")))
    events.append((61 * S, "JOH_PILE_ESTIMATE", estimate(61 * S, 1.0, 0.0, 60.0)))
    # Bumper: pressed at 1 s (held to 1.5 s), pressed again at 1.8 s (within 1 s of the last
    # press: the same bump), and at 4 s: two bumps.
    for t, p in ((1.0, True), (1.5, False), (1.8, True), (2.0, False), (4.0, True), (4.2, False)):
        events.append((int(t * S), "BUMP_JOH", bump(int(t * S), p)))
    # Joh's CMs: Wander 0-10 s, Vacuum 10-14 s, Wander 14-40 s; LitterInView only in Vacuum.
    for k in range(0, 401):
        t = k * S // 10
        a = "Vacuum" if 10 * S <= t < 14 * S else "Wander"
        events.append((t, "ABBA_STATE_JOH", state(t, a, 0.9 if a == "Vacuum" else 0.1)))
    # Joh placed the first pile at 13 s, 1.1 m ahead and 0.1 m left (the truth: 1 m ahead).
    events.append((13 * S, "JOH_PILE_ESTIMATE", estimate(13 * S, 1.1, 0.1, 12.0)))
    # The second report (30 s), unseen, placed by Flo's odometry at 31 s 1 m ahead and 0.4 m
    # right: 0.4 m off the true pile, which was vacuumed 170 s after that report.
    events.append((31 * S, "JOH_PILE_RECKONED", estimate(31 * S, 1.0, -0.4, 30.0)))
    # The pile's particles are in the pile (2) at 12 s; one vacuumed (3) at 13 s (in Vacuum),
    # two of three at 100 s, all three at 200 s; one particle off the floor at 100 s.
    events.append((12 * S, "SIM_LITTER", litter(12 * S, [2, 2, 2, 0, 0])))
    events.append((13 * S, "SIM_LITTER", litter(13 * S, [3, 2, 2, 0, 0])))
    events.append((100 * S, "SIM_LITTER", litter(100 * S, [3, 3, 2, 0, 3])))
    events.append((200 * S, "SIM_LITTER", litter(200 * S, [3, 3, 3, 0, 3])))
    for t, ch, m in sorted(events, key=lambda e: e[0]):
        log.write_event(t, ch, m.encode())
    log.close()
    with open(out / "sim_metrics.json", "w") as f:
        json.dump({"piles": [{"by": "flo", "t": 11.5, "x": 2.0, "y": 1.0, "count": 3},
                             {"by": "joh", "t": 11.5, "x": 9.0, "y": 9.0, "count": 1}]}, f)
    return joh_report.analyse(str(out), BUILD)


def test_counts_announcements_once_and_bumps_by_press(report):
    assert report["piles_announced"] == 3
    assert report["bumps"] == 2
    assert report["piles_seen_made"] == 2          # the reckoned one is not among them
    assert report["piles_reckoned"] == 1


def test_time_by_cm_and_fd_fractions(report):
    assert report["time_by_cm_s"] == {"Wander": 36.0, "Vacuum": 4.0}
    assert report["fd_true_fraction"]["LitterInView"] == pytest.approx(40 / 401, abs=1e-3)


def test_flo_sightings_within_range_against_the_truth(report):
    e = report["flo_pose_error_m"]
    assert e["samples"] == 2                       # the one at 2.9 m is beyond flo.max_range_m
    assert e["median"] == pytest.approx((0.03 + 0.8) / 2)
    assert report["flo_false_sightings"] == 1      # 0.8 m off
    t = report["flo_pose_error_true_m"]
    assert t["samples"] == 1 and t["median"] == pytest.approx(0.03)
    assert report["flo_pose_error_all_m"]["samples"] == 3
    assert report["flo_heading_error_deg"]["median"] == pytest.approx(math.degrees(0.05))
    c = report["flo_heading_error_checked_deg"]    # the one read from the pattern: 0.1 rad off
    assert c["samples"] == 1 and c["median"] == pytest.approx(math.degrees(0.1))


def test_pile_error_and_vacuumed_within_180_s(report):
    p = report["pile_position_error_m"]
    assert p["samples"] == [pytest.approx(math.hypot(0.1, 0.1))]
    assert p["max"] == pytest.approx(math.hypot(0.1, 0.1))
    assert report["piles_vacuumed"] == 1           # 80% of its three gone at 200 s: 188 s on
    assert report["seen_piles_vacuumed_in_180s"] == 0
    assert report["piles_seen_made_without_pile"] == 1   # the report at 60 s
    r = report["reckoned_pile_position_error_m"]
    assert r["samples"] == [pytest.approx(0.4)] and r["median"] == pytest.approx(0.4)
    assert report["reckoned_piles_vacuumed_in_180s"] == 1


def test_vacuumed_by_the_cm_active_then(report):
    # 13 s in Vacuum; 100 s and 200 s after the last state (Wander at 40 s), which holds.
    assert report["vacuumed_by_cm"] == {"Vacuum": {"from_piles": 1, "loose": 0},
                                        "Wander": {"from_piles": 2, "loose": 1}}
    assert list(report["vacuumed_by_cm"]) == ["Wander", "Vacuum"]   # most first


def test_percentile_and_interpolation():
    assert joh_report._pct([], 0.5) is None
    assert joh_report._pct([3, 1, 2], 0.5) == 2
    assert joh_report._pct([0, 10], 0.95) == pytest.approx(9.5)
    track = [(0, (0.0, 0.0, 3.0)), (10, (1.0, 2.0, -3.0))]
    x, y, th = joh_report._interp(track, 5)
    assert (x, y) == (0.5, 1.0)
    assert th == pytest.approx(3.0 + math.remainder(-6.0, 2 * math.pi) / 2)   # the short way round
    assert joh_report._interp(track, 11) is None and joh_report._interp(track, 0) == (0.0, 0.0, 3.0)


def test_how_far_joh_was_from_flo_at_each_dump(report):
    d = report["flo_distance_at_dumps_m"]
    assert d["samples"] == 2                       # the retry at 35 s counted once
    assert d["min"] == pytest.approx(2.0) and d["max"] == pytest.approx(3.5)
    assert d["median"] == pytest.approx(2.75)
    assert d["within_finder_range"] == 1           # flo.max_range_m 2.4

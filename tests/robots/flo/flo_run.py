"""Helpers for the Flo stack tests: run scripts/launch, read report.json and run.lcmlog."""
import json
import math
import os
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
sys.path.insert(0, os.path.join(ROOT, "tests/integration"))
import lcmlog  # noqa: E402
from proctree import run_whole  # noqa: E402

BUILD = os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build"))
LAB = os.path.join(ROOT, "config/scenarios/lab.yaml")
FLO_CFG = yaml.safe_load(open(os.path.join(ROOT, "config/flo.yaml")))


def launch(out, duration, can="udpmc", scenario=LAB, extra=(), timeout=600, popen=False):
    cmd = [sys.executable, os.path.join(ROOT, "scripts/lib/launch.py"), "--duration", str(duration),
           "--robots", "flo", "--can", can, "--scenario", scenario, "--out", out, "--build-dir", BUILD,
           "--quiet"] + list(extra)
    if popen:
        return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Given up early when the pace so far cannot end in time (the sim's log says who it waited for).
    run_whole(cmd, ROOT, timeout, explain=lambda: lcmlog.where_it_got(out),
              give_up=lcmlog.pace_give_up(out, duration, timeout))
    return report(out)


def report(out):
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def types():
    return lcmlog.import_types(BUILD)


def events(out, channels):
    """(channel, decoded message) for the given channels {name: type} of run.lcmlog."""
    for ch, data, _ in lcmlog.events(os.path.join(out, "run.lcmlog")):
        t = channels.get(ch)
        if t is not None:
            yield ch, t.decode(data)


def flo_truth(out):
    """[(t, x, y, theta)] of Flo from SIM_TRUTH (20 Hz)."""
    cl = types()
    res = []
    for _, m in events(out, {"SIM_TRUTH": cl.sim_truth_t}):
        for r in m.robots:
            if r.name == "flo":
                res.append((m.utime * 1e-6, r.pose.x, r.pose.y, r.pose.theta))
    return res


def speeds(track):
    """[(t, speed m/s, turn rad/s)] between consecutive truth samples."""
    out = []
    for (t0, x0, y0, a0), (t1, x1, y1, a1) in zip(track, track[1:]):
        dt = t1 - t0
        if dt > 0:
            out.append((t1, math.hypot(x1 - x0, y1 - y0) / dt, abs(math.remainder(a1 - a0, 2 * math.pi)) / dt))
    return out


def learnt_correlations(path):
    """{(cm, fd): w} from a learnt-state file."""
    s = yaml.safe_load(open(path))
    out = {}
    def walk(node, cm=None):
        if isinstance(node, dict):
            if "cm" in node and "fd" in node and ("w" in node or "corr" in node):
                out[(node["cm"], node["fd"])] = float(node.get("w", node.get("corr")))
            for k, v in node.items():
                walk(v, cm)
        elif isinstance(node, list):
            for v in node:
                walk(v, cm)
    walk(s)
    return out

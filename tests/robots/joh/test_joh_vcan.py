"""The whole set (sim, drive_flo and drive_joh, vision_server, unix_host, flo, joh) on the
standard lab in lockstep, seed 1, on vcan through scripts/launch (a kernel CAN stack: user-mode
Linux where this kernel has none; Flo's motors on vcan0, Joh's on vcan1), against the same
run on udpmc, which this test makes too (inside scripts/netns-run, as a subprocess):
- every process ends cleanly and the run lasts its duration;
- each robot's controller put its motors on its own SocketCAN bus;
- the run is the same to the bit as on udpmc: the world's state_hash, the litter, the piles
  and report.json's robots.joh figures;
- Joh drove (its true travel, SIM_TRUTH) and vacuumed (the vacuum motor, node 3 of Joh's
  bus, turning: DRIVE_CMD_JOH.tool_on from drive_joh, litter vacuumed) over vcan1.
JOH_VCAN_DURATION gives the simulated seconds (CTest sets it)."""
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
sys.path.insert(0, os.path.join(ROOT, "tests/integration"))
import lcmlog  # noqa: E402
from proctree import run_whole  # noqa: E402

BUILD = os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build"))
DURATION = float(os.environ.get("JOH_VCAN_DURATION", "90"))
KEEP_LOGS = os.environ.get("JOH_VCAN_KEEP_LCMLOG") == "1"   # else run.lcmlog (2.5 MB a sim second) goes


def launch_cmd(out, can):
    return [sys.executable, os.path.join(ROOT, "scripts/lib/launch.py"), "--lockstep", "--seed", "1",
            "--duration", f"{DURATION:g}", "--can", can, "--out", out, "--build-dir", BUILD, "--quiet"]


def report(out):
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def joh_on_the_bus(out, cleaning):
    """Joh's true travel (SIM_TRUTH, 20 Hz), the ticks its vacuum motor ran (DRIVE_CMD_JOH,
    which drive_joh sends from what came over the CAN bus; DRIVE_STATE_JOH, the sim's side),
    the vacuum's last load, and drive_joh's and joh's last HEALTH counters."""
    travel, last = 0.0, None
    cmd_ticks = cmd_on = state_on = 0
    load = None
    health = {}
    for ch, data, _ in lcmlog.events(os.path.join(out, "run.lcmlog")):
        if ch == "SIM_TRUTH":
            for r in cleaning.sim_truth_t.decode(data).robots:
                if r.name == "joh":
                    if last is not None:
                        travel += math.hypot(r.pose.x - last[0], r.pose.y - last[1])
                    last = (r.pose.x, r.pose.y)
        elif ch == "DRIVE_CMD_JOH":
            cmd_ticks += 1
            cmd_on += cleaning.drive_command_t.decode(data).tool_on
        elif ch == "DRIVE_STATE_JOH":
            m = cleaning.drive_state_t.decode(data)
            state_on += m.tool_on
            load = m.tool_load
        elif ch == "HEALTH":
            m = cleaning.health_t.decode(data)
            if m.name in ("drive_joh", "joh"):
                health[m.name] = dict(zip(m.counter_names, m.counter_values))
    return {"travel_m": travel, "cmd_ticks": cmd_ticks, "tool_on_ticks": cmd_on, "tool_on_state_ticks": state_on,
            "tool_load": load, "health": health}


def guest_env():
    """The environment the vcan run's processes get beyond ours (scripts/vcan-run --guest-env):
    on a host with AMX, glibc steered off AVX, which changes its maths in the last bit."""
    out = subprocess.run([os.path.join(ROOT, "scripts/vcan-run"), "--guest-env"], capture_output=True, text=True,
                         check=True).stdout
    return dict(line.split("=", 1) for line in out.splitlines() if "=" in line)


def host_cpu():
    """The host's CPU model and the features that change user-mode Linux's ways (AMX: the
    FXSAVE fallback) or the maths (AVX2, FMA, AVX-512): for reading a slow or odd CI run."""
    model, flags = "?", set()
    with open("/proc/cpuinfo") as f:
        for line in f:
            k, _, v = line.partition(":")
            if k.strip() == "model name" and model == "?":
                model = v.strip()
            elif k.strip() == "flags" and not flags:
                flags = set(v.split())
    return f"{model}, {os.cpu_count()} CPUs, " + " ".join(
        f for f in ("avx2", "fma", "avx512f", "amx_tile") if f in flags)


def test_joh_stack_on_vcan_is_udpmc_to_the_bit(tmp_path):
    vcan_out, udpmc_out = str(tmp_path / "vcan"), str(tmp_path / "udpmc")
    extra = guest_env()
    print(f"\n[joh vcan] host: {host_cpu()}; the guest's extra environment: {extra or 'none'}")
    VCAN_TIMEOUT = 2000   # the whole test took 166 s on 2026-12-23, 948 s on 2026-12-22
    try:
        # The reference: the same run on udpmc, in a network namespace of its own, with what
        # the guest's processes get (to the bit alike).
        run_whole([os.path.join(ROOT, "scripts/netns-run")] + launch_cmd(udpmc_out, "udpmc"), ROOT, 240,
                  explain=lambda: lcmlog.where_it_got(udpmc_out), env={**os.environ, **extra})
        # Given up early when the pace so far cannot end in time: the why (the sim's log says
        # which participants its resends waited for) comes sooner.
        text = run_whole(launch_cmd(vcan_out, "vcan"), ROOT, VCAN_TIMEOUT,
                         explain=lambda: lcmlog.where_it_got(vcan_out),
                         give_up=lcmlog.pace_give_up(vcan_out, DURATION, VCAN_TIMEOUT))
        if not os.path.exists("/sys/class/net/vcan0"):
            assert "running the process set inside scripts/vcan-run" in text, text
        ref, rep = report(udpmc_out), report(vcan_out)

        # 1. Every process ended cleanly, and the run lasted its duration.
        for r in (ref, rep):
            for name, p in r["processes"].items():
                assert p["exit_status"] == 0 and not p["deaths"] and p["restarts"] == 0, (r["can"], name, p)
            assert abs(r["sim_seconds"] - DURATION) < 1e-6, (r["can"], r["sim_seconds"])
            assert "analysis_error" not in r["robots"]["joh"], r["robots"]["joh"]
        assert rep["can"] == "vcan" and ref["can"] == "udpmc"

        # 2. Each controller put its motors on its own SocketCAN bus (and on udpmc in the reference).
        def log(out, name):
            with open(os.path.join(out, "logs", f"{name}.log"), errors="replace") as f:
                return f.read()
        assert "joh's motor bus on socketcan:vcan1" in log(vcan_out, "joh")
        assert "flo's motor bus on socketcan:vcan0" in log(vcan_out, "flo")
        assert "joh's motor bus on udpmc:239.74.163.2:43114" in log(udpmc_out, "joh")
        assert "flo's motor bus on udpmc:239.74.163.2:43113" in log(udpmc_out, "flo")

        # 3. The same run to the bit: the world, the litter, the piles, Joh's figures.
        jv, ju = rep["robots"]["joh"], ref["robots"]["joh"]
        print(f"[joh vcan {DURATION:g} s] state_hash {rep['state_hash']} (udpmc {ref['state_hash']}); "
              f"wall {rep['wall_seconds']:.1f} s on vcan ({rep['wall_seconds'] / DURATION:.2f} s a sim second, "
              f"{rep.get('lockstep_resends')} ticks published again), {ref['wall_seconds']:.1f} s on udpmc "
              f"({ref.get('lockstep_resends')}); litter {rep['litter']}")
        print("robots.joh:", json.dumps({k: v for k, v in jv.items() if k != "pile_position_error_m"}))
        assert rep["state_hash"] == ref["state_hash"]
        assert rep["litter"] == ref["litter"]
        assert rep["piles"] == ref["piles"]
        for k in ("piles_announced", "piles_seen_made", "piles_vacuumed", "bumps", "collisions", "distance_m",
                  "coverage_m2", "time_by_cm_s", "fd_true_fraction", "flo_pose_error_m", "pile_position_error_m"):
            assert k in jv, k
        assert jv == ju, {k: (jv.get(k), ju.get(k)) for k in set(jv) | set(ju) if jv.get(k) != ju.get(k)}
        assert rep["robots"]["flo"] == ref["robots"]["flo"]

        # 4. Joh drove and vacuumed over vcan1.
        cleaning = lcmlog.import_types(BUILD)
        b = joh_on_the_bus(vcan_out, cleaning)
        dj, jh = b["health"]["drive_joh"], b["health"]["joh"]
        print(f"Joh on vcan1: true travel {b['travel_m']:.2f} m (sim's distance_m {jv['distance_m']:.2f}); vacuum on "
              f"{b['tool_on_ticks']} of {b['cmd_ticks']} ticks, load {b['tool_load']}; drive_joh CAN rx "
              f"{dj.get('can_rx')} tx {dj.get('can_tx')}, syncs {dj.get('syncs')}")
        # Seed 1 on the lab: 3.7 m in 20 s, 10.2 m in 60 s, 24.1 m in 150 s, 28.6 m in 180 s (on
        # udpmc and vcan alike; the sim's distance_m agrees; 11.6 m in 90 s on 2026-12-24):
        # about half that pace asked.
        assert b["travel_m"] > 0.08 * DURATION
        assert abs(b["travel_m"] - jv["distance_m"]) < 0.05 * jv["distance_m"] + 0.1
        # The vacuum motor (node 3) ran for most of the run (seed 1: 89% of the ticks in 60 s, 92% in 150 s,
        # 80% in 90 s on 2026-12-24),
        # the sim saw it on whenever drive_joh said so, and it picked litter up.
        assert b["cmd_ticks"] >= 100 * DURATION - 1
        assert b["tool_on_ticks"] > 0.3 * b["cmd_ticks"]
        assert abs(b["tool_on_state_ticks"] - b["tool_on_ticks"]) <= 2
        assert rep["litter"]["vacuumed"] > 0 and b["tool_load"] == rep["litter"]["vacuumed"]
        # The bus itself: CANopen traffic both ways, no errors, Joh's motors ready.
        assert dj["can_rx"] > 0 and dj["can_tx"] > 0
        assert dj["can_send_errors"] == 0 and dj["can_malformed"] == 0 and dj["lockstep_sync_timeouts"] == 0
        assert all(dj[f"node{n}.heartbeat_timeouts"] == 0 and dj[f"node{n}.rejected"] == 0 for n in (1, 2, 3))
        assert jh["motors_ready"] == 1 and jh["sdo_timeouts"] == 0 and jh["can_send_errors"] == 0 and jh["emcys"] == 0
    finally:
        if not KEEP_LOGS:   # the records are large; report.json, sim_metrics.json and logs/ stay
            for out in (vcan_out, udpmc_out):
                if os.path.isdir(out):
                    for f in os.listdir(out):
                        if f.endswith(".lcmlog"):
                            os.remove(os.path.join(out, f))

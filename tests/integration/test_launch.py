"""The run contract of scripts/launch: the whole process set starts, publishes HEALTH,
stops within 2 s of SIGINT, reports a process that dies, and leaves a playable LCM log."""
import json
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
import lcmlog  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build"))
PY = os.path.join(ROOT, ".venv/bin/python")
SCENARIO = os.environ.get("CLEANING_TEST_SCENARIO", os.path.join(ROOT, "config/scenarios/lab.yaml"))
LAUNCH = [PY, os.path.join(ROOT, "scripts/lib/launch.py"), "--build-dir", BUILD, "--quiet", "--scenario", SCENARIO]
PROCESSES = {"sim", "drive_flo", "drive_joh", "vision_server", "unix_host", "flo", "joh"}


def run_launch(tmp_path, *args, timeout=120):
    out = tmp_path / "run"
    r = subprocess.run(LAUNCH + ["--out", str(out)] + list(args), capture_output=True, text=True, timeout=timeout)
    report = json.loads((out / "report.json").read_text())
    return r, report, out


STARTED = []


def start_launch(tmp_path, *args):
    out = tmp_path / "run"
    p = subprocess.Popen(LAUNCH + ["--out", str(out)] + list(args), stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    STARTED.append(p)
    return p, out


def teardown_function(_):
    # A failed test must not leave a process set running behind it.
    while STARTED:
        p = STARTED.pop()
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


def wait_for_health(out, names, timeout=30):
    """Waits until every named process has written its start-up line in its log."""
    end = time.time() + timeout
    while time.time() < end:
        if all((out / "logs" / f"{n}.log").exists() and "starting" in (out / "logs" / f"{n}.log").read_text()
               for n in names):
            return True
        time.sleep(0.2)
    return False


def test_lockstep_run_brings_up_every_process_and_logs_their_messages(tmp_path):
    r, rep, out = run_launch(tmp_path, "--lockstep", "--duration", "20", "--seed", "7")
    assert r.returncode == 0, r.stdout + r.stderr
    assert set(rep["processes"]) == PROCESSES
    for name, p in rep["processes"].items():
        assert p["exit_status"] == 0, (name, p)
        assert p["health_seen"], name
        assert p["restarts"] == 0 and p["deaths"] == []
        assert p["decode_errors"] == 0
        # Its CPU time, from wait4: something, and no more than the machine could give it.
        assert 0 < p["cpu_seconds"] <= rep["wall_seconds"] * os.cpu_count(), (name, p, rep["wall_seconds"])
    assert abs(rep["sim_seconds"] - 20.0) < 1e-6
    assert rep["seed"] == 7
    assert rep["wall_seconds"] > 0
    for k in ("scenario", "processes", "robots", "sim_seconds", "wall_seconds", "seed"):
        assert k in rep
    # No robot thrown or tipped over; the people and the door each have a waiting time.
    assert rep["upsets"] == []
    assert {"alice", "bob", "corridor"} <= set(rep["actors"]), rep["actors"]
    for r in ("flo", "joh"):
        assert rep["robots"][r]["upsets"] == 0 and rep["robots"][r]["max_speed_m_s"] < 1.0, rep["robots"][r]
    for n in PROCESSES:
        assert (out / "logs" / f"{n}.log").stat().st_size > 0, n

    cleaning = lcmlog.import_types(BUILD)
    health_from, ticks = set(), set()
    for ch, data, _ in lcmlog.events(str(out / "run.lcmlog")):
        if ch == "HEALTH":
            health_from.add(cleaning.health_t.decode(data).name)
        elif ch == "SIM_CLOCK":
            ticks.add(cleaning.sim_clock_t.decode(data).tick)
    assert health_from == PROCESSES
    # 20 s at 100 Hz is ticks 0..2000. The recorder is a lockstep participant: the sim waits
    # for it, so not one tick is missing from the record, however busy the machine.
    assert ticks == set(range(2001)), sorted(set(range(2001)) - ticks)[:20]
    rec = rep["recorder"]
    assert rec["deaths"] == [] and rec["exit_status"] == 0 and rec["write_errors"] == 0, rec
    assert rec["ticks"] == 2001 and rec["parts"] == ["run.lcmlog"], rec


def test_a_lockstep_run_of_the_whole_set_repeats_to_the_bit(tmp_path):
    """Seven processes, two CAN buses, the radio relay and the vision server: with the same
    seed, two lockstep runs end in the same world (state hash) after the same commands."""
    runs = []
    for k in ("a", "b"):
        d = tmp_path / k
        d.mkdir()
        r, rep, out = run_launch(d, "--lockstep", "--duration", "30", "--seed", "11")
        assert r.returncode == 0, r.stdout + r.stderr
        # Per channel: the record interleaves the processes' messages as they happened to arrive.
        cmds = {}
        for ch, data, _ in lcmlog.events(str(out / "run.lcmlog")):
            if ch in ("DRIVE_CMD_FLO", "DRIVE_CMD_JOH", "ODOMETRY_FLO", "ODOMETRY_JOH", "JOH/VISION_FLO"):
                cmds.setdefault(ch, []).append(data)
        runs.append((rep, cmds))
    (ra, ca), (rb, cb) = runs
    assert ra["state_hash"] == rb["state_hash"]
    assert len(ca) == 5 and min(len(v) for v in ca.values()) > 50
    for ch in ca:
        assert ca[ch] == cb[ch], ch
    for robot in ("flo", "joh"):
        assert ra["robots"][robot]["distance_m"] == rb["robots"][robot]["distance_m"] > 0.5, robot
    # No tick was decided by a wall-clock timeout: the drives closed their SYNC-less ticks
    # on the master's acknowledgement, the masters never gave up waiting for the drives.
    cleaning = lcmlog.import_types(BUILD)
    last = {}
    for ch, data, _ in lcmlog.events(str(tmp_path / "b" / "run" / "run.lcmlog")):
        if ch == "HEALTH":
            h = cleaning.health_t.decode(data)
            last[h.name] = dict(zip(h.counter_names, h.counter_values))
    for d in ("drive_flo", "drive_joh"):
        assert last[d]["lockstep_sync_timeouts"] == 0 and last[d]["syncs"] > 1000, (d, last[d])
    for m in ("flo", "joh"):
        assert last[m]["lockstep_settle_timeouts"] == 0, (m, last[m])


def test_sigint_stops_everything_within_two_seconds(tmp_path):
    p, out = start_launch(tmp_path, "--rtf", "1", "--duration", "600")
    assert wait_for_health(out, PROCESSES), "processes did not start"
    time.sleep(2.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    p.wait(timeout=30)
    took = time.monotonic() - t0
    rep = json.loads((out / "report.json").read_text())
    per = {n: (pr["stop_seconds"], pr["killed_at_stop"]) for n, pr in rep["processes"].items()}
    assert rep["stop_seconds"] <= 2.0, (rep["stop_seconds"], per)
    assert took < 6.0
    assert rep["ended_by"].startswith("signal")
    for name, pr in rep["processes"].items():
        assert pr["exit_status"] == 0, (name, pr)   # stopped cleanly, not killed
        assert pr["last_state"] == "stopping", (name, pr)
    assert 1.0 < rep["sim_seconds"] < 60.0


def test_a_process_that_dies_is_reported_and_restarted(tmp_path):
    p, out = start_launch(tmp_path, "--rtf", "1", "--duration", "600")
    assert wait_for_health(out, PROCESSES)
    time.sleep(1.0)
    pid = int(subprocess.check_output(["pgrep", "-P", str(p.pid), "-f", "bin/joh --name joh"]).split()[0])
    os.kill(pid, signal.SIGKILL)
    time.sleep(2.0)
    p.send_signal(signal.SIGINT)
    text, _ = p.communicate(timeout=30)
    rep = json.loads((out / "report.json").read_text())
    joh = rep["processes"]["joh"]
    assert joh["deaths"] == [-9], joh
    assert joh["restarts"] == 1
    assert joh["cpu_seconds"] > 0, joh   # both of its lives, the killed one too
    assert "process joh died" in text
    assert p.returncode == 1       # a run with a death does not end cleanly


def test_a_recorder_that_dies_is_restarted_into_the_next_part_of_the_record(tmp_path):
    p, out = start_launch(tmp_path, "--lockstep", "--duration", "600")
    assert wait_for_health(out, PROCESSES)
    time.sleep(2.0)
    pid = int(subprocess.check_output(["pgrep", "-P", str(p.pid), "-f", "bin/lcm_recorder"]).split()[0])
    size_at_kill = (out / "run.lcmlog").stat().st_size
    os.kill(pid, signal.SIGKILL)
    time.sleep(3.0)
    p.send_signal(signal.SIGINT)
    text, _ = p.communicate(timeout=30)
    rep = json.loads((out / "report.json").read_text())
    rec = rep["recorder"]
    assert rec["deaths"] == [-9] and rec["parts"] == ["run.lcmlog", "run.1.lcmlog"], rec
    assert "the recorder died" in text and "run.1.lcmlog" in text
    assert p.returncode == 1
    # The first part keeps what was flushed before the kill; the second goes on from there.
    cleaning = lcmlog.import_types(BUILD)
    first = [cleaning.sim_clock_t.decode(d).tick for c, d, _ in lcmlog.events(str(out / "run.lcmlog"))
             if c == "SIM_CLOCK"]
    second = [cleaning.sim_clock_t.decode(d).tick for c, d, _ in lcmlog.events(str(out / "run.1.lcmlog"))
              if c == "SIM_CLOCK"]
    assert (out / "run.lcmlog").stat().st_size >= size_at_kill > 0
    assert first and second and second[0] > first[-1] and len(second) > 100, (first[-3:], second[:3])
    # Lockstep waited for the new recorder: none of the ticks it recorded has a gap.
    assert sorted(set(second)) == list(range(second[0], max(second) + 1))


def test_a_killed_launcher_leaves_no_process_behind(tmp_path):
    # A test's timeout or a user's kill -9 must not leave a process set running.
    p, out = start_launch(tmp_path, "--rtf", "1", "--duration", "600")
    assert wait_for_health(out, PROCESSES)
    children = [int(x) for x in subprocess.check_output(["pgrep", "-P", str(p.pid)]).split()]
    assert len(children) == len(PROCESSES) + 1, children      # the set and the recorder
    p.kill()
    p.wait()
    end = time.time() + 5
    alive = children
    while alive and time.time() < end:
        alive = [c for c in children if os.path.exists(f"/proc/{c}") and
                 open(f"/proc/{c}/stat").read().split()[2] != "Z"]
        time.sleep(0.1)
    assert alive == [], alive


def test_undecodable_messages_are_counted_per_process(tmp_path):
    p, out = start_launch(tmp_path, "--rtf", "1", "--duration", "600")
    assert wait_for_health(out, PROCESSES)
    import lcm
    lc = lcm.LCM("udpm://239.255.76.67:7667?ttl=0")
    for _ in range(3):
        lc.publish("SIM_CLOCK", b"\x00garbage that is not a sim_clock_t")
        time.sleep(0.05)
    time.sleep(2.5)                 # a health period for the counts to be published
    p.send_signal(signal.SIGINT)
    p.wait(timeout=30)
    rep = json.loads((out / "report.json").read_text())
    for name in PROCESSES - {"sim"}:
        assert rep["processes"][name]["decode_errors"] == 3, (name, rep["processes"][name])
        assert rep["processes"][name]["exit_status"] == 0


def test_bad_arguments_are_named(tmp_path):
    r = subprocess.run(LAUNCH + ["--robots", "flo,bob"], capture_output=True, text=True)
    assert r.returncode == 2 and "unknown robot 'bob'" in r.stderr
    r = subprocess.run(LAUNCH + ["--scenario", "/nonexistent.yaml"], capture_output=True, text=True)
    assert r.returncode == 2 and "/nonexistent.yaml: no such file" in r.stderr
    r = subprocess.run(LAUNCH + ["--lockstep", "--rtf", "2"], capture_output=True, text=True)
    assert r.returncode == 2


def test_set_overrides_reach_the_named_process_and_bad_ones_are_named(tmp_path):
    r = subprocess.run(LAUNCH + ["--set", "wheels.guard=true"], capture_output=True, text=True)
    assert r.returncode == 2 and "--set wheels.guard=true: expected PROCESS:KEY=VALUE" in r.stderr
    r = subprocess.run(LAUNCH + ["--out", str(tmp_path / "bob"), "--robots", "flo", "--set", "joh:x=1"],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "no process 'joh' in this run" in r.stderr
    # A misspelt key reaches flo, which refuses it by name: the override was passed on.
    r = subprocess.run(LAUNCH + ["--out", str(tmp_path / "run"), "--lockstep", "--duration", "20",
                                 "--set", "flo:wheels.gaurd=true"], capture_output=True, text=True, timeout=120)
    # The whole output on failure: pytest elides the middle of a long string, where the
    # launcher says which process died first and why (a fresh clone's suite once saw drive_joh and flo end
    # uncleanly here, and no refusal by flo; not seen on this machine since, under load either).
    assert r.returncode == 1, r.stdout
    assert "flo refused its configuration" in r.stdout, r.stdout
    assert "--set wheels.gaurd=true: unknown key 'wheels.gaurd'" in r.stdout, r.stdout


def test_a_configuration_error_stops_the_run_at_once_and_is_named(tmp_path):
    import shutil
    conf = tmp_path / "config"
    shutil.copytree(os.path.join(ROOT, "config"), conf)
    with open(conf / "flo.yaml", "a") as f:
        f.write("control_hzz: 50\n")
    env = dict(os.environ, CLEANING_CONFIG_DIR=str(conf))
    t0 = time.monotonic()
    r = subprocess.run(LAUNCH + ["--out", str(tmp_path / "run"), "--lockstep", "--duration", "20"],
                       capture_output=True, text=True, timeout=120, env=env)
    assert time.monotonic() - t0 < 20
    assert r.returncode == 1
    assert "flo refused its configuration" in r.stdout, r.stdout
    assert "flo.yaml:" in r.stdout and "unknown key 'control_hzz'" in r.stdout, r.stdout
    rep = json.loads((tmp_path / "run" / "report.json").read_text())
    assert rep["processes"]["flo"]["deaths"] == [2]
    assert rep["processes"]["flo"]["restarts"] == 0

#!/usr/bin/env python3
"""The run contract: start the whole process set on a scenario, show progress, stop it
cleanly at the end or on Ctrl-C, and leave run.lcmlog, logs/ and report.json in --out."""
import argparse
import ctypes
import datetime
import json
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
RECORDER = "recorder"   # the recorder's lockstep participant name
CAN_DEFAULT = {"flo": "vcan0", "joh": "vcan1"}


def parse_args(argv):
    p = argparse.ArgumentParser(prog="scripts/launch", description=__doc__)
    p.add_argument("--scenario", default=os.path.join(ROOT, "config/scenarios/lab.yaml"))
    p.add_argument("--robots", default="flo,joh", help="comma-separated subset of flo,joh")
    p.add_argument("--duration", type=float, default=900.0, help="sim seconds (default 900)")
    p.add_argument("--seed", type=int, default=1)
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--lockstep", action="store_true", help="lockstep: as fast as the processes allow")
    mode.add_argument("--rtf", type=float, default=None, help="real-time factor (default 1)")
    p.add_argument("--can", choices=["auto", "vcan", "udpmc"], default="auto")
    p.add_argument("--out", default=None, help="output folder (default runs/<timestamp>/)")
    p.add_argument("--build-dir", default=os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build")))
    p.add_argument("--lcm-url", default=os.environ.get("CLEANING_LCM_URL", DEFAULT_LCM_URL))
    p.add_argument("--max-restarts", type=int, default=3, help="restarts of a process that dies")
    # Longer than the 2 s a stop is meant to take: a robot still writing its learnt state to a
    # slow disk is waited for, not killed with what it learnt since its last save.
    p.add_argument("--stop-grace", type=float, default=5.0, help="seconds between SIGINT and SIGKILL")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--set", action="append", default=[], metavar="PROCESS:KEY=VALUE",
                   help="override a parameter of one process, e.g. flo:wheels.guard=true (repeatable)")
    a = p.parse_args(argv)
    a.robots = [r for r in a.robots.split(",") if r]
    for r in a.robots:
        if r not in ("flo", "joh"):
            p.error(f"--robots: unknown robot '{r}' (known: flo, joh)")
    if not a.robots:
        p.error("--robots: name at least one robot")
    if a.rtf is not None and a.rtf < 0:
        p.error("--rtf must be positive (or 0 for unpaced)")
    a.sets = {}
    for s in a.set:
        name, sep, assignment = s.partition(":")
        if not sep or "=" not in assignment or not assignment.split("=", 1)[0]:
            p.error(f"--set {s}: expected PROCESS:KEY=VALUE (e.g. flo:wheels.guard=true)")
        a.sets.setdefault(name, []).append(assignment)
    if not os.path.exists(a.scenario):
        p.error(f"--scenario {a.scenario}: no such file")
    if ":" not in a.lcm_url or "ttl=0" not in a.lcm_url and "ttl=1" not in a.lcm_url:
        p.error(f"--lcm-url {a.lcm_url}: give an explicit ttl (ttl=0 keeps traffic on this host)")
    return a


def can_url(mode, robot):
    iface = CAN_DEFAULT[robot]
    port = 43113 + (0 if robot == "flo" else 1)
    if mode == "vcan":
        return f"socketcan:{iface}"
    if mode == "udpmc":
        return f"udpmc:239.74.163.2:{port}"
    return f"auto:{iface}:239.74.163.2:{port}"   # SocketCAN if the interface exists, else this udpmc bus


_LIBC = ctypes.CDLL(None, use_errno=True)   # prctl, loaded before any fork
_LAUNCHER_PID = os.getpid()


def die_with_launcher():
    """In the child, before exec: SIGKILL when the launcher dies (PR_SET_PDEATHSIG), so a
    launcher killed by a test's timeout or by SIGKILL leaves no process set behind. Each child
    has a session of its own (a Ctrl-C reaches the launcher only, which stops them in order)."""
    PR_SET_PDEATHSIG = 1
    _LIBC.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != _LAUNCHER_PID:   # the launcher died before prctl: do not start at all
        os._exit(1)


class Proc:
    def __init__(self, name, argv, log_dir, participant):
        self.name, self.argv, self.log_dir, self.participant = name, argv, log_dir, participant
        self.popen = None
        self.restarts = 0
        self.exit_status = None     # last exit status (negative = signal)
        self.deaths = []            # abnormal exits while the run was going on
        self.health = {}
        self.stop_s = None          # seconds from the launcher's stop to this process's exit
        self.killed = False         # SIGKILLed at the stop: it outlived its grace period
        self.cpu_s = 0.0            # user + system CPU seconds, over all its starts

    def start(self):
        self.log = open(os.path.join(self.log_dir, f"{self.name}.log"), "ab")
        self.popen = subprocess.Popen(self.argv, stdout=self.log, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, start_new_session=True,
                                      preexec_fn=die_with_launcher)
        self.exit_status = None

    def poll(self):
        if self.popen is None:
            return self.exit_status
        # Reaped here with wait4 rather than by Popen, for the CPU time it used (which process
        # makes a run slow, in user-mode Linux above all, is a question users ask).
        try:
            pid, status, usage = os.wait4(self.popen.pid, os.WNOHANG)
        except ChildProcessError:   # not ours to wait for any more: Popen says what it can
            pid, status, usage = self.popen.pid, None, None
        if pid == 0:
            return None
        if status is None:
            r = self.popen.poll()
        else:
            r = self.popen.returncode = os.waitstatus_to_exitcode(status)
            self.cpu_s += usage.ru_utime + usage.ru_stime
        if r is not None:
            self.exit_status = r
            self.popen = None
            self.log.close()
        return r

    def alive(self):
        if self.popen is None:
            return False
        # A look that leaves the exit to poll() (which records it, and the CPU time).
        try:
            return os.waitid(os.P_PID, self.popen.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT) is None
        except ChildProcessError:
            return False

    def signal(self, sig):
        if self.alive():
            try:
                os.killpg(self.popen.pid, sig)
            except ProcessLookupError:
                pass


class Monitor:
    """Follows HEALTH, SIM_CLOCK and SIM_METRICS over LCM for the progress line and report."""

    def __init__(self, url):
        sys.path.insert(0, os.path.join(ARGS.build_dir, "lcmtypes/python"))
        from cleaning import health_t, sim_clock_t, sim_metrics_t  # noqa: E402
        import udpm_listen  # its own socket, not python lcm's receive thread (why: its docstring)
        self.types = {"HEALTH": health_t, "SIM_CLOCK": sim_clock_t, "SIM_METRICS": sim_metrics_t}
        self.listener = udpm_listen.Listener(url, self.types, self.on)
        self.health, self.clock, self.metrics = {}, None, None
        self.decode_errors = 0

    def on(self, channel, data):
        try:
            msg = self.types[channel].decode(data)
        except Exception:
            self.decode_errors += 1
            return
        if channel == "HEALTH":
            self.health[msg.name] = msg
        elif channel == "SIM_CLOCK":
            self.clock = msg
        else:
            self.metrics = msg

    def spin(self, timeout_s):
        self.listener.spin(timeout_s)


def metrics_dict(m):
    if m is None:
        return None
    return {"initial": m.initial, "on_floor": m.on_floor, "in_brush": m.in_brush,
            "in_piles": m.in_piles, "vacuumed": m.vacuumed,
            "wall_zone_initial": m.wall_zone_initial, "wall_zone_on_floor": m.wall_zone_on_floor}


def reexec_on_vcan(argv):
    """--can vcan on a kernel without vcan: run the whole set inside scripts/vcan-run, which
    gives a real kernel CAN stack (user-mode Linux) with vcan0 and vcan1 up."""
    print("[launch] this kernel has no vcan0: running the process set inside scripts/vcan-run "
          "(user-mode Linux, one CPU: slower than udpmc)", flush=True)
    cmd = [os.path.join(ROOT, "scripts/vcan-run"), "--mem", "2048M", "--timeout", "86400", "--",
           sys.executable, os.path.abspath(__file__)] + argv
    env = dict(os.environ, CLEANING_INSIDE_VCAN_RUN="1")
    return subprocess.call(cmd, env=env)


def main(argv):
    global ARGS
    ARGS = a = parse_args(argv)
    if a.can == "vcan" and not os.path.exists("/sys/class/net/vcan0"):
        if os.environ.get("CLEANING_INSIDE_VCAN_RUN"):
            sys.exit("scripts/launch: --can vcan: no vcan0 even inside scripts/vcan-run")
        return reexec_on_vcan(argv)
    bindir = os.path.join(a.build_dir, "bin")
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", stamp))
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    lockstep = a.lockstep
    rtf = 1.0 if a.rtf is None else a.rtf

    common = ["--lcm-url", a.lcm_url]   # each process's stdout and stderr go to logs/<name>.log
    clock = ["--lockstep"] if lockstep else ["--clock", "sim"]
    procs = []

    def sets(name):  # this process's --set overrides, as its own --set arguments
        return [x for kv in a.sets.get(name, []) for x in ("--set", kv)]

    def add(name, exe, extra, participant=True):
        argv = [os.path.join(bindir, exe), "--name", name] + common + (clock if participant else []) + extra + sets(name)
        procs.append(Proc(name, argv, logs, participant))

    for r in a.robots:
        add(f"drive_{r}", "drive_node", ["--robot", r, "--bus", can_url(a.can, r)])
    if "joh" in a.robots:
        add("vision_server", "vision_server", [])
    add("unix_host", "unix_host", [])
    for r in a.robots:
        # Each robot keeps what its ABBA network learns in the run's folder: every run starts from
        # the designer's correlations (and repeats), and leaves what it learnt behind.
        learnt = ["--set", f"abba.learnt_file={os.path.join(out, r + '.learnt.yaml')}"] if r in ("flo", "joh") else []
        add(r, r, ["--bus", can_url(a.can, r)] + learnt)
    participants = [p.name for p in procs] + ([RECORDER] if lockstep else [])
    sim_argv = [os.path.join(bindir, "sim"), "--name", "sim"] + common + [
        "--scenario", os.path.abspath(a.scenario), "--seed", str(a.seed), "--duration", str(a.duration),
        "--robots", ",".join(a.robots), "--map", os.path.join(out, "map.png"),
        "--metrics-out", os.path.join(out, "sim_metrics.json")]
    sim_argv += (["--lockstep", "--participants", ",".join(participants)] if lockstep else ["--rtf", str(rtf)])
    sim_argv += sets("sim")
    sim = Proc("sim", sim_argv, logs, False)
    known = [p.name for p in procs] + ["sim"]
    for name in a.sets:
        if name not in known:
            sys.exit(f"scripts/launch: --set {name}:...: no process '{name}' in this run (processes: {', '.join(known)})")

    for p in procs + [sim, Proc("recorder", [os.path.join(bindir, "lcm_recorder")], logs, False)]:
        if not os.access(p.argv[0], os.X_OK):
            sys.exit(f"scripts/launch: {p.argv[0]} is missing: build first (scripts/build)")

    tty = sys.stdout.isatty() and not a.quiet
    say = lambda s: print(f"[launch] {s}", flush=True)  # noqa: E731
    say(f"output: {out}")
    say(f"scenario {os.path.relpath(a.scenario, ROOT)}, robots {','.join(a.robots)}, seed {a.seed}, "
        f"{'lockstep' if lockstep else f'rtf {rtf}'}, {a.duration:g} sim s, can {a.can}")

    stop = {"sig": None}

    def on_signal(sig, _):
        stop["sig"] = sig
    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    # The record: our recorder writes lcm-logger's format; in lockstep it is a participant,
    # so the set waits for it and a burst on a busy machine cannot overflow its socket (what
    # lcm-logger lost under load). A large socket buffer and a head start on the CPU (nice -5
    # where we may) cover the rtf modes, where nothing waits for the record.
    sep = "&" if "?" in a.lcm_url else "?"
    logger_url = a.lcm_url if "recv_buf_size" in a.lcm_url else f"{a.lcm_url}{sep}recv_buf_size=4194304"
    def logger_first():
        die_with_launcher()
        try:
            os.nice(-5)
        except PermissionError:
            pass
    rec = {"parts": [], "deaths": [], "proc": None}

    def start_recorder():
        # A recorder that dies is restarted into the next part of the record (run.1.lcmlog, ...):
        # what the first one wrote stays as it was.
        n = len(rec["parts"])
        part = "run.lcmlog" if n == 0 else f"run.{n}.lcmlog"
        rec["parts"].append(part)
        rec["stats"] = os.path.join(out, "recorder.json" if n == 0 else f"recorder.{n}.json")
        rec["proc"] = subprocess.Popen(
            [os.path.join(bindir, "lcm_recorder"), f"--lcm-url={logger_url}", "--stats-out", rec["stats"],
             os.path.join(out, part)] + (["--lockstep", "--name", RECORDER] if lockstep else []),
            stdout=open(os.path.join(logs, "recorder.log"), "ab"), stderr=subprocess.STDOUT,
            start_new_session=True, preexec_fn=logger_first)
    start_recorder()
    mon = Monitor(a.lcm_url)
    wall0 = time.monotonic()
    for p in procs:
        p.start()
    sim.start()
    say(f"started {len(procs) + 1} processes: {', '.join(p.name for p in procs + [sim])}")

    last_line = 0.0
    ended_by = None
    while True:
        mon.spin(0.1)
        if stop["sig"] is not None:
            ended_by = f"signal {stop['sig']}"
            break
        rc = rec["proc"].poll()
        if rc is not None:
            rec["deaths"].append(rc)
            say(f"the recorder died (exit status {rc}); the record goes on in run.{len(rec['parts'])}.lcmlog")
            start_recorder()
        rc = sim.poll()
        if rc is not None:
            ended_by = "duration" if rc == 0 else f"sim exited with status {rc}"
            break
        if ended_by:
            break
        for p in procs:
            was_alive = p.popen is not None
            rc = p.poll()
            if was_alive and rc == 0:
                continue   # a clean exit (the sim's last tick tells participants to stop)
            if rc is not None and was_alive:
                p.deaths.append(rc)
                say(f"process {p.name} died (exit status {rc}); see {os.path.relpath(logs, os.getcwd())}/{p.name}.log")
                if rc == 1:
                    # Status 1 is a run that failed once begun (pal/unit: an exception): say
                    # what, and restart it.
                    say(f"{p.name} failed: {last_error(p)}")
                elif rc == 2:
                    # Status 2 is an exception before the run began (a parameter, an argument, or
                    # what setup could not open): a restart would fail the same way.
                    say(f"{p.name} refused its configuration: {last_error(p)}")
                    ended_by = f"{p.name} refused its configuration"
                    break
                if p.restarts < a.max_restarts:
                    p.restarts += 1
                    say(f"restarting {p.name} ({p.restarts}/{a.max_restarts})")
                    p.start()
        now = time.monotonic()
        if now - last_line >= (0.5 if tty else 5.0) and not a.quiet:
            last_line = now
            line = progress(mon, procs + [sim], now - wall0)
            if tty:
                print("\r\033[K" + line, end="", flush=True)
            else:
                print(line, flush=True)
    if tty:
        print()
    say(f"stopping ({ended_by})")
    # The sim's last tick tells participants to stop; give them a second, then SIGINT, then the
    # grace period, then SIGKILL.
    t_stop = time.monotonic()
    everyone = procs + [sim]
    if ended_by != "duration":
        for p in everyone:
            p.signal(signal.SIGINT)
    deadline = time.monotonic() + a.stop_grace
    sent_int = ended_by != "duration"
    def note_exits():
        for p in everyone:
            if p.stop_s is None and not p.alive():
                p.stop_s = round(time.monotonic() - t_stop, 3)
    while any(p.alive() for p in everyone):
        mon.spin(0.05)
        note_exits()
        if not sent_int and time.monotonic() > t_stop + min(1.0, a.stop_grace / 2):
            for p in everyone:
                p.signal(signal.SIGINT)
            sent_int = True
            deadline = time.monotonic() + a.stop_grace
        if time.monotonic() > deadline:
            for p in everyone:
                if p.alive():
                    say(f"{p.name} did not stop within {a.stop_grace} s of SIGINT: killed")
                    p.signal(signal.SIGKILL)
                    p.killed = True
            time.sleep(0.1)
            break
    stop_seconds = time.monotonic() - t_stop
    note_exits()
    for p in everyone:
        p.poll()
    mon.spin(0.2)
    rec["proc"].send_signal(signal.SIGINT)
    try:
        rec["proc"].wait(timeout=5)
    except subprocess.TimeoutExpired:
        say("the recorder did not stop within 5 s of SIGINT: killed")
        rec["proc"].kill()
        rec["proc"].wait()
    wall = time.monotonic() - wall0

    report = {
        "scenario": os.path.relpath(os.path.abspath(a.scenario), ROOT),
        "seed": a.seed,
        "robots": {},
        "mode": "lockstep" if lockstep else f"rtf {rtf}",
        "can": a.can,
        "sim_seconds": (mon.clock.sim_utime * 1e-6) if mon.clock else 0.0,
        "wall_seconds": round(wall, 3),
        "stop_seconds": round(stop_seconds, 3),
        "ended_by": ended_by,
        "processes": {},
        "monitor_decode_errors": mon.decode_errors,
        "monitor_malformed_datagrams": mon.listener.malformed,
        "lcm_log": "run.lcmlog",
        "recorder": recorder_report(rec),
    }
    if lockstep:
        # Ticks the sim published again for want of an acknowledgement (0.2 s each; the sim's
        # log names who it waited for): what a slow lockstep run spent waiting on.
        sim_h = mon.health.get("sim")
        counters = dict(zip(sim_h.counter_names, sim_h.counter_values)) if sim_h else {}
        report["lockstep_resends"] = int(counters["lockstep_resends"]) if "lockstep_resends" in counters else None
    for p in everyone:
        h = mon.health.get(p.name)
        report["processes"][p.name] = {
            "exit_status": p.exit_status,
            "restarts": p.restarts,
            "deaths": p.deaths,
            "decode_errors": h.decode_errors if h else None,
            "last_state": h.state if h else None,
            "health_seen": h is not None,
            "overruns": h.overruns if h else None,
            # Which process held the stop up, and whether it had to be killed.
            "stop_seconds": p.stop_s,
            "killed_at_stop": p.killed,
            "cpu_seconds": round(p.cpu_s, 3),
        }
    # The sim's own final measurements (written at its end) are exact; the last
    # SIM_METRICS seen over LCM stands in when the sim did not get to write them.
    sim_metrics = os.path.join(out, "sim_metrics.json")
    if os.path.exists(sim_metrics):
        with open(sim_metrics) as f:
            sm = json.load(f)
        report["litter"] = sm["litter"]
        report["piles"] = sm["piles"]
        report["state_hash"] = sm["state_hash"]
        # Robots thrown or tipped over (a physics fault, named with time and place) and how
        # long each person and door waited for a robot in its way.
        report["upsets"] = sm.get("upsets", [])
        report["actors"] = sm.get("actors", {})
        # Every collision's start: which robot, which part, what it touched (by scenario line).
        report["collision_events"] = sm.get("collision_events", [])
        # The sim's own clock at its end: the monitor (a best-effort LCM listener) can miss
        # the last ticks on a loaded machine.
        report["sim_seconds"] = sm.get("sim_seconds", report["sim_seconds"])
        for name, rm in sm.get("robots", {}).items():
            report["robots"].setdefault(name, {}).update(rm)
    elif mon.metrics is not None:
        report["litter"] = metrics_dict(mon.metrics)
        for rm in mon.metrics.robots:
            report["robots"].setdefault(rm.name, {}).update(
                {"distance_m": rm.distance_m, "collisions": rm.collisions, "coverage_m2": rm.coverage_m2})
    if os.path.exists(os.path.join(out, "map.png")):
        report["map"] = "map.png"
    for r in a.robots:
        report["robots"].setdefault(r, {})
    if report.get("litter") and report["litter"].get("initial"):
        report["litter"]["vacuumed_fraction"] = report["litter"]["vacuumed"] / report["litter"]["initial"]
    if "joh" in a.robots and os.path.exists(os.path.join(out, "run.lcmlog")):
        try:   # Joh's section 2 figures against the sim's truth (scripts/lib/joh_report.py)
            import joh_report
            report["robots"]["joh"].update(joh_report.analyse(out, a.build_dir))
        except Exception as e:  # noqa: BLE001  (a report without them, and why)
            report["robots"]["joh"]["analysis_error"] = f"{type(e).__name__}: {e}"
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    bad = [n for n, p in report["processes"].items() if p["exit_status"] not in (0,) or p["deaths"]]
    r = report["recorder"]
    if r["deaths"] or r["exit_status"] != 0 or r["write_errors"]:
        bad.append("recorder")
    say(f"{report['sim_seconds']:.1f} sim s in {wall:.1f} wall s; stopped in {stop_seconds:.2f} s"
        + (f"; {report['lockstep_resends']} ticks published again for want of an acknowledgement (sim.log says whose)"
           if report.get("lockstep_resends") else ""))
    for n, p in report["processes"].items():
        say(f"  {n:14s} exit {p['exit_status']!s:4s} restarts {p['restarts']}  decode errors {p['decode_errors']}")
    if report.get("litter"):
        l = report["litter"]
        say(f"  litter: {l['initial']} initial, {l['on_floor']} on floor, {l['in_piles']} in piles, "
            f"{l['vacuumed']} vacuumed")
    j = report["robots"].get("joh", {})
    if "piles_announced" in j:
        say(f"  joh: piles announced {j['piles_announced']}, seen made {j['piles_seen_made']}, placed by Flo's odometry "
            f"{j['piles_reckoned']}, vacuumed {j['piles_vacuumed']}; pile error median "
            f"{j['pile_position_error_m']['median']}; bumps {j['bumps']}")
    say(f"  recorder: {r['events']} messages, {r['ticks']} ticks in {', '.join(r['parts'])}"
        + (f"; died {len(r['deaths'])} times" if r["deaths"] else ""))
    say(f"report: {os.path.join(out, 'report.json')}")
    if bad:
        say(f"processes that did not end cleanly: {', '.join(bad)}")
        return 1
    return 0 if ended_by in ("duration",) or (ended_by or "").startswith("signal") else 1


def recorder_report(rec):
    """What the recorder wrote (its --stats-out of each part), its deaths and exit status."""
    r = {"parts": rec["parts"], "deaths": rec["deaths"], "exit_status": rec["proc"].returncode,
         "events": 0, "bytes": 0, "write_errors": 0, "ticks": 0}
    for n in range(len(rec["parts"])):
        path = os.path.join(os.path.dirname(rec["stats"]), "recorder.json" if n == 0 else f"recorder.{n}.json")
        try:
            with open(path) as f:
                st = json.load(f)
        except (OSError, ValueError):
            continue   # a part whose recorder died wrote no summary
        for k in ("events", "bytes", "write_errors", "ticks"):
            r[k] += st.get(k, 0)
    return r


def last_error(p):
    """The error line a process printed before it exited, for the terminal."""
    try:
        with open(os.path.join(p.log_dir, f"{p.name}.log"), errors="replace") as f:
            lines = [l.strip() for l in f if ": error: " in l]
        return lines[-1] if lines else "(no error line in its log)"
    except OSError:
        return "(no log)"


def progress(mon, procs, wall):
    parts = []
    if mon.clock:
        t = mon.clock.sim_utime * 1e-6
        parts.append(f"t={t:7.1f} s  {t / wall if wall > 0 else 0:5.1f}x")
    else:
        parts.append("t=   --   (waiting for the sim)")
    if mon.metrics:
        m = mon.metrics
        parts.append(f"litter left {m.on_floor + m.in_brush + m.in_piles}/{m.initial}")
    states = []
    for p in procs:
        h = mon.health.get(p.name)
        st = ("dead" if not p.alive() and p.exit_status not in (None, 0) else
              (h.state if h else ("up" if p.alive() else "exited")))
        states.append(f"{p.name}:{st}")
    parts.append(" ".join(states))
    return " | ".join(parts)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

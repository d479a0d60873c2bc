"""Reading the LCM logs that scripts/launch records, with the generated Python types."""
import os
import sys


def import_types(build_dir):
    sys.path.insert(0, os.path.join(build_dir, "lcmtypes/python"))
    import cleaning  # noqa: F401
    return cleaning


def events(path):
    import lcm
    log = lcm.EventLog(path, "r")
    for ev in log:
        yield ev.channel, ev.data, ev.timestamp


def last_sim_clock(out):
    """The sim time (s) of the last SIM_CLOCK in OUT/run.lcmlog, or None; read by headers,
    not decoded (the log may be large). OSError when there is no log."""
    import struct
    last = None
    with open(os.path.join(out, "run.lcmlog"), "rb") as f:
        while True:
            h = f.read(28)
            if len(h) < 28:
                break
            _, _, _, cl, dl = struct.unpack(">Iqqii", h)
            if cl < 0 or dl < 0:
                break
            ch = f.read(cl)
            if ch == b"SIM_CLOCK" and dl >= 24:
                body = f.read(dl)
                if len(body) < 24:   # the event being written as we read
                    break
                last = struct.unpack(">q", body[16:24])[0] * 1e-6  # after the fingerprint and tick
            else:
                f.seek(dl, 1)
    return last


def pace_give_up(out, duration, timeout, after_s=300.0):
    """For proctree.run_whole(give_up=...): after AFTER_S wall seconds, why a run of DURATION
    sim seconds cannot end within TIMEOUT at the pace it has kept so far (or None)."""
    def check(elapsed):
        if elapsed < after_s:
            return None
        try:
            sim = last_sim_clock(out) or 0.0
        except OSError:
            sim = 0.0
        if sim <= 0.0:
            return f"no sim time after {elapsed:.0f} s"
        projected = elapsed / sim * duration
        if projected <= timeout:
            return None
        return (f"{sim:.1f} of {duration:g} sim s in {elapsed:.0f} wall s ({elapsed / sim:.1f} wall s a sim "
                f"second): at that pace {projected:.0f} s, more than its {timeout:g} s")
    return check


def where_it_got(out):
    """What a run that ran out of time had done: the sim time of the last SIM_CLOCK in its
    run.lcmlog and the last lines of each process log. For a test's timeout message."""
    lines = []
    try:
        last = last_sim_clock(out)
        lines.append(f"run.lcmlog: last SIM_CLOCK sim {last:.2f} s" if last is not None else "run.lcmlog: no SIM_CLOCK")
    except OSError as e:
        lines.append(f"run.lcmlog: {e}")
    logs = os.path.join(out, "logs")
    for name in sorted(os.listdir(logs)) if os.path.isdir(logs) else []:
        with open(os.path.join(logs, name), errors="replace") as f:
            tail = f.read().splitlines()[-3:]
        lines += [f"{name}: {t}" for t in tail]
    return "\n".join(lines)

"""The process tree from /proc, for the integration tests that stop or kill what a launcher
started: a process's parent and session, its children, all its descendants."""
import os
import signal
import subprocess
import time


def stat(pid):
    """(parent, session) of a process, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()   # the name may hold spaces and ')'
        return int(fields[1]), int(fields[3])
    except (OSError, ValueError, IndexError):
        return None


def _by_parent():
    kids = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            s = stat(int(d))
            if s:
                kids.setdefault(s[0], []).append(int(d))
    return kids


def children(pid):
    return _by_parent().get(pid, [])


def descendants(pid):
    kids, out, todo = _by_parent(), [], [pid]
    while todo:
        for c in kids.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def stop_tree(p):
    """Stop a subprocess.Popen started with start_new_session=True and all it started:
    SIGTERM to the processes of its session (a launcher, scripts/vcan-run and its `timeout`,
    which passes the signal on to user-mode Linux, whose kernel has a session of its own and
    shuts down on it); what is left after 30 s, SIGKILL."""
    tree = [p.pid] + descendants(p.pid)
    for pid in tree:
        s = stat(pid)
        if s and s[1] == p.pid:
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(stat(pid) for pid in tree[1:]):
        p.poll()
        time.sleep(0.5)
    for pid in tree + descendants(p.pid):
        if stat(pid):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    p.wait()


def run_whole(cmd, cwd, timeout, explain=None, env=None, give_up=None, every=30.0):
    """CMD in a session of its own, to its end: its output (stdout and stderr) as text, and
    an AssertionError if it fails. Out of time, or stopped by CTest or a Ctrl-C, the whole
    of it is stopped (stop_tree), so that no process set or user-mode Linux is left running;
    a timeout's error adds explain(), if given (e.g. lcmlog.where_it_got). ENV: the
    environment (None: this one's). GIVE_UP(elapsed_s), asked every EVERY seconds, returns why
    the run cannot end in time (it is then stopped as on a timeout) or None."""
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         start_new_session=True, env=env)
    t0 = time.monotonic()
    try:
        while True:
            left = timeout - (time.monotonic() - t0)
            try:
                # communicate() may be called again after its timeout (the output is kept).
                text, _ = p.communicate(timeout=max(0.0, min(left, every if give_up else left)))
                break
            except subprocess.TimeoutExpired:
                elapsed = time.monotonic() - t0
                why = give_up(elapsed) if give_up and elapsed < timeout else None
                if why or elapsed >= timeout:
                    raise AssertionError(
                        f"{' '.join(cmd)} " + (f"given up after {elapsed:.0f} s: {why}" if why
                                               else f"did not finish within {timeout} s")
                        + (f"; it had got to:\n{explain()}" if explain else "")) from None
    except BaseException:
        stop_tree(p)
        raise
    assert p.returncode == 0, text
    return text

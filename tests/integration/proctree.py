"""The process tree from /proc, for the integration tests that stop or kill what a launcher
started: a process's parent and session, its children, all its descendants."""
import os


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

"""Shared helpers for the canbus peer tests (udpmc and vcan).

CTest runs each test function through scripts/vcan-run, so every test has its own network
namespace (or user-mode Linux guest) with multicast routed to lo; CANBUS names the binary.
"""
import os
import random
import re
import select
import subprocess
import time

import pytest

GROUP = "239.74.163.2"  # python-can's IPv4 default; our namespace is private
PORT = 43113
UDPMC = f"udpmc:{GROUP}:{PORT}"


@pytest.fixture(scope="session")
def canbus():
    path = os.environ.get("CANBUS")
    assert path, "set CANBUS to the canbus binary (CTest does)"
    assert os.access(path, os.X_OK), f"CANBUS={path} is not executable"
    return path


def run(*cmd, timeout=60, check=True):
    """Runs a command to its end; returns the CompletedProcess (text)."""
    p = subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout)
    if check:
        assert p.returncode == 0, f"{cmd} -> {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


class Lines:
    """A background process whose stdout is read line by line with timeouts."""

    def __init__(self, *cmd):
        self.cmd = list(cmd)
        self.proc = subprocess.Popen(self.cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=False)
        self._buf = b""

    def line(self, timeout=10.0):
        deadline = time.monotonic() + timeout
        while b"\n" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            r, _, _ = select.select([self.proc.stdout], [], [], left)
            if not r:
                return None
            chunk = os.read(self.proc.stdout.fileno(), 65536)
            if not chunk:
                return None
            self._buf += chunk
        line, self._buf = self._buf.split(b"\n", 1)
        return line.decode()

    def finish(self, timeout=30):
        """Waits for exit; returns (returncode, remaining stdout, stderr)."""
        out, err = self.proc.communicate(timeout=timeout)
        return self.proc.returncode, (self._buf + out).decode(), err.decode()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
        return self.finish()


def candump_line(name, m, indent_sff=False):
    """candump 2020.11's line for a frame (dict with id, ext, rtr, err, dlc, data)."""
    if m["err"]:
        ident = f"{m['id'] | 0x20000000:08X}"
    elif m["ext"]:
        ident = f"{m['id']:08X}"
    else:
        ident = ("     " if indent_sff else "") + f"{m['id']:03X}"
    s = f"  {name}  {ident}   [{m['dlc']}] "
    if m["rtr"]:
        return s + " remote request"
    s += "".join(f" {b:02X}" for b in m["data"])
    return s + ("   ERRORFRAME" if m["err"] else "")


def cansend_text(m):
    head = f"{m['id'] | 0x20000000:08X}#" if m["err"] else (f"{m['id']:08X}#" if m["ext"] else f"{m['id']:03X}#")
    return head + (f"R{m['dlc']}" if m["rtr"] else bytes(m["data"]).hex().upper())


def frame(ident, ext=False, rtr=False, data=b"", dlc=None, err=False):
    return {"id": ident, "ext": ext or err, "rtr": rtr, "err": err, "dlc": len(data) if dlc is None else dlc,
            "data": b"" if rtr else bytes(data)}


def sample_frames(n_random=200, seed=1997, errors=False):
    """Edge cases plus random frames, deterministic."""
    rng = random.Random(seed)
    fs = [frame(0x000), frame(0x7FF, data=b"\xff" * 8), frame(0x123, data=b"\xde\xad\xbe\xef"),
          frame(0x080, data=bytes(8)), frame(0x001, rtr=True, dlc=0), frame(0x002, rtr=True, dlc=8),
          frame(0x00000000, ext=True), frame(0x1FFFFFFF, ext=True, data=bytes(range(8))),
          frame(0x12345678, ext=True, rtr=True, dlc=3)]
    fs += [frame(0x321, data=bytes(range(n))) for n in range(9)]
    if errors:
        fs.append(frame(0x004, err=True, data=bytes([0, 0x10, 0, 0, 0, 0, 0, 0])))
    for _ in range(n_random):
        ext = rng.random() < 0.5
        rtr = rng.random() < 0.1
        ident = rng.randrange(1 << 29) if ext else rng.randrange(1 << 11)
        n = rng.randrange(9)
        fs.append(frame(ident, ext=ext, rtr=rtr, dlc=n, data=b"" if rtr else bytes(rng.randrange(256) for _ in range(n))))
    return fs


STAT_TOTAL = re.compile(r"total (\d+) frames in ([\d.]+) s; (\d+) frames/s over ([\d.]+) s of traffic, "
                        r"bus load ([\d.]+)% of (\d+) bit/s; (\d+) bits, malformed (\d+), dropped (\d+)")


def parse_stat_total(text):
    m = STAT_TOTAL.search(text)
    assert m, f"no total line in canbus stat output:\n{text}"
    keys = ["frames", "seconds", "rate", "span", "load", "bitrate", "bits", "malformed", "dropped"]
    return {k: float(v) for k, v in zip(keys, m.groups())}

"""scripts/launch --can vcan on a kernel without vcan: the whole process set runs inside
user-mode Linux on a real kernel CAN stack, and the robots' motors come up over it."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build"))
PY = os.path.join(ROOT, ".venv/bin/python")


def test_a_lockstep_run_on_vcan(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run([PY, os.path.join(ROOT, "scripts/lib/launch.py"), "--build-dir", BUILD, "--quiet",
                        "--can", "vcan", "--lockstep", "--duration", "5", "--robots", "flo", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    rep = json.loads((out / "report.json").read_text())
    assert abs(rep["sim_seconds"] - 5.0) < 1e-6
    for name, p in rep["processes"].items():
        assert p["exit_status"] == 0 and p["deaths"] == [] and p["restarts"] == 0, (name, p)
    flo_log = (out / "logs" / "flo.log").read_text()
    assert "motor bus on socketcan:vcan0" in flo_log
    if not os.path.exists("/sys/class/net/vcan0"):
        assert "running the process set inside scripts/vcan-run" in r.stdout

"""vision_server as a process over real LCM, fed by a stand-in camera: a client's templates
are matched and its results published on VISION_RESULTS_<CLIENT>, bad requests are
refused and counted in HEALTH without harming the server, free space and litter messages
come with every frame, and in lockstep a frame sent before a tick is processed (its
results published) before the tick is acknowledged. Each test runs in its own network
namespace (CMake runs each through scripts/netns-run)."""
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BUILD = os.environ.get("CLEANING_BUILD_DIR", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(BUILD, "lcmtypes/python"))
import lcm  # noqa: E402
from cleaning import (camera_model_t, free_space_t, health_t, image_t, litter_seen_t, lockstep_ack_t,  # noqa: E402
                      lockstep_register_t, sim_clock_t, vision_results_t, vision_template_t)

URL = "udpm://239.255.76.67:7667?ttl=0"
W, H = 320, 240


def carpet(seed):
    """A carpet-like texture (about the sim's grey level and contrast), 2 px blobs."""
    rng = np.random.default_rng(seed)
    small = rng.normal(105, 22, (H // 2 + 2, W // 2 + 2))
    big = np.repeat(np.repeat(small, 2, axis=0), 2, axis=1)[:H, :W]
    return np.clip(big, 0, 255).astype(np.uint8)


def image(pixels, frame, utime=None):
    m = image_t()
    m.utime = frame * 33333 if utime is None else utime
    m.frame = frame
    m.width, m.height = W, H
    m.size = W * H
    m.data = pixels.tobytes()
    return m


def camera_model():
    m = camera_model_t()
    m.utime, m.width, m.height = 0, W, H
    m.fx = m.fy = 290.0
    m.cx, m.cy = 159.5, 119.5
    m.k1, m.k2 = -0.18, 0.03
    m.height_m, m.tilt_rad, m.forward_m = 0.8, 0.4363, 0.12
    return m


def template(client, tid, op, x=0, y=0, size=16, mag=1, r=8):
    t = vision_template_t()
    t.utime, t.client, t.id, t.op = 0, client, tid, op
    t.size, t.mag_x, t.mag_y = size, mag, mag
    t.src_x, t.src_y = x, y
    t.win_x, t.win_y, t.win_w, t.win_h = x - r, y - r, 2 * r + 1, 2 * r + 1
    t.track = True
    return t


class Bus:
    def __init__(self):
        self.lc = lcm.LCM(URL)
        self.got = {}
        for ch, typ in [("VISION_RESULTS_TESTER", vision_results_t), ("VISION_FREE_SPACE", free_space_t),
                        ("VISION_LITTER", litter_seen_t), ("HEALTH", health_t), ("LOCKSTEP_ACK", lockstep_ack_t),
                        ("LOCKSTEP_REGISTER", lockstep_register_t)]:
            self.got[ch] = []
            self.lc.subscribe(ch, lambda c, d, typ=typ: self.got[c].append((time.time(), typ.decode(d))))

    def spin(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            self.lc.handle_timeout(20)

    def wait(self, pred, seconds, what):
        end = time.time() + seconds
        while time.time() < end:
            if pred():
                return
            self.lc.handle_timeout(20)
        raise AssertionError("timed out waiting for " + what)

    def publish(self, ch, msg):
        self.lc.publish(ch, msg.encode())

    def health(self):
        hs = [m for _, m in self.got["HEALTH"] if m.name == "vision_server"]
        return dict(zip(hs[-1].counter_names, hs[-1].counter_values)) if hs else {}


def start(*extra):
    return subprocess.Popen([os.path.join(BUILD, "bin/vision_server"), "--log-level", "info"] +
                            list(extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def stop(p):
    p.send_signal(2)
    try:
        out, _ = p.communicate(timeout=5)
    except subprocess.TimeoutExpired:
        p.kill()
        out, _ = p.communicate()
    return out


def wait_up(bus):
    bus.wait(lambda: bus.health(), 10, "the vision server's HEALTH")


def test_templates_loaded_by_a_client_are_matched_and_results_published():
    bus = Bus()
    p = start()
    try:
        wait_up(bus)
        a = carpet(1)
        bus.publish("CAMERA_MODEL_JOH", camera_model())
        bus.publish("CAMERA_JOH", image(a, 1))
        bus.spin(0.3)
        bus.publish("VISION_TEMPLATE", template("tester", 1, vision_template_t.OP_LOAD, 100, 80))
        bus.publish("VISION_TEMPLATE", template("tester", 2, vision_template_t.OP_LOAD, 200, 150, size=8, mag=2))
        bus.spin(0.3)
        b = np.roll(np.roll(a, 3, axis=1), -2, axis=0)  # the scene moved 3 right, 2 up
        bus.publish("CAMERA_JOH", image(b, 2))
        bus.wait(lambda: any(m.frame == 2 for _, m in bus.got["VISION_RESULTS_TESTER"]), 5, "results for frame 2")
        r = [m for _, m in bus.got["VISION_RESULTS_TESTER"] if m.frame == 2][0]
        assert r.client == "tester" and r.n == 2
        assert list(r.id) == [1, 2]
        assert (r.x[0], r.y[0], r.sad[0]) == (103, 78, 0)
        assert (r.x[1], r.y[1], r.sad[1]) == (203, 148, 0)
        bus.wait(lambda: bus.health().get("templates") == 2 and bus.health().get("clients") == 1, 5, "2 templates in HEALTH")
        h = bus.health()
        assert h["frames"] >= 2 and h["time_templates_ms"] >= 0
    finally:
        out = stop(p)
    assert p.returncode == 0, out


def test_bad_requests_are_refused_counted_and_harmless():
    bus = Bus()
    p = start()
    try:
        wait_up(bus)
        bus.publish("CAMERA_JOH", image(carpet(2), 1))
        bus.spin(0.3)
        bad = [template("tester", 1, 7, 10, 10),                               # unknown op
               template("tester", 5, vision_template_t.OP_MOVE, 10, 10),       # id not found
               template("tester", 5, vision_template_t.OP_REMOVE),             # id not found
               template("tester", 1, vision_template_t.OP_LOAD, 310, 10),      # partly outside
               template("tester", 1, vision_template_t.OP_LOAD, 10, 10, size=12),  # size
               template("tester", 1, vision_template_t.OP_LOAD, 10, 10, mag=5)]    # magnification
        for t in bad:
            bus.publish("VISION_TEMPLATE", t)
        bus.publish("VISION_TEMPLATE", template("tester", 1, vision_template_t.OP_LOAD, 50, 50))  # a good one after
        bus.spin(0.2)
        bus.publish("CAMERA_JOH", image(carpet(2), 2))
        bus.wait(lambda: bus.health().get("bad_requests") == 6, 5, "6 bad requests in HEALTH")
        h = bus.health()
        assert h["bad_unknown_op"] == 1 and h["bad_id_not_found"] == 2 and h["bad_outside"] == 1
        assert h["bad_bad_size"] == 1 and h["bad_bad_mag"] == 1
        bus.wait(lambda: any(m.frame == 2 for _, m in bus.got["VISION_RESULTS_TESTER"]), 3, "the good template's results")
        assert p.poll() is None
    finally:
        out = stop(p)
    assert p.returncode == 0, out
    assert "unknown op 7" in out and "outside the 320x240 frame" in out and "size 12" in out and "magnification 5x5" in out, out


def test_free_space_and_litter_messages_come_with_every_frame(tmp_path):
    bus = Bus()
    # Calibration mode first, on frames of this stand-in's carpet.
    cal = str(tmp_path / "free_space.yaml")
    c = start("--calibrate", cal, "--set", "calibration.frames=8", "--set", "calibration.every=1")
    try:
        wait_up(bus)
        for f in range(1, 20):
            bus.publish("CAMERA_JOH", image(carpet(100 + f), f))
            bus.spin(0.05)
            if c.poll() is not None:
                break
        out, _ = c.communicate(timeout=5)
    finally:
        if c.poll() is None:
            stop(c)
    assert c.returncode == 0, out
    assert "calibration written to " + cal in out, out
    assert os.path.exists(cal)
    bus.got["HEALTH"].clear()
    p = start("--set", "free_space.calibration=" + cal)
    try:
        wait_up(bus)
        bus.publish("CAMERA_MODEL_JOH", camera_model())
        bus.spin(0.2)
        for f in range(1, 6):
            px = carpet(10 + f)
            px[:40, :] = 105                          # a flat wall across the top
            yy, xx = np.mgrid[:H, :W]
            px[(xx - 200) ** 2 + (yy - 170) ** 2 < 100] = 225   # a pale pile
            bus.publish("CAMERA_JOH", image(px, f))
            bus.spin(0.1)
        bus.wait(lambda: len(bus.got["VISION_LITTER"]) >= 5 and len(bus.got["VISION_FREE_SPACE"]) >= 5, 5, "5 of each")
        for _, fs in bus.got["VISION_FREE_SPACE"]:
            assert (fs.rows, fs.cols, fs.n) == (12, 16, 192)
            free = list(fs.is_free)
            assert not any(free[:32])                 # the wall's two rows of cells
            assert sum(free[32:]) > 100
        assert sorted(m.frame for _, m in bus.got["VISION_LITTER"]) == [1, 2, 3, 4, 5]
        found = 0
        for _, lt in bus.got["VISION_LITTER"]:
            lt.u, lt.v, lt.floor_x, lt.floor_y = list(lt.u), list(lt.v), list(lt.floor_x), list(lt.floor_y)
            assert lt.n == len(lt.u) == len(lt.floor_x)
            found += any(abs(u - 200) < 15 and abs(v - 170) < 15 and fx > 0 and fy < 0
                         for u, v, fx, fy in zip(lt.u, lt.v, lt.floor_x, lt.floor_y))
        assert found >= 4, found
    finally:
        out = stop(p)
    assert p.returncode == 0, out


def test_in_lockstep_a_frame_is_processed_before_its_tick_is_acknowledged():
    bus = Bus()
    p = start("--lockstep")
    try:
        bus.wait(lambda: any(m.name == "vision_server" and m.join for _, m in bus.got["LOCKSTEP_REGISTER"]), 10,
                 "the vision server's registration")
        bus.publish("CAMERA_MODEL_JOH", camera_model())
        late = []
        for tick in range(12):
            if tick % 3 == 0:                         # a frame every third tick, sent before the tick
                bus.publish("CAMERA_JOH", image(carpet(tick), tick // 3, utime=tick * 10000))
            c = sim_clock_t()
            c.tick, c.sim_utime, c.tick_utime, c.wall_utime = tick, tick * 10000, 10000, 0
            c.lockstep, c.rtf, c.stopping = True, 0.0, False
            bus.publish("SIM_CLOCK", c)
            bus.wait(lambda: any(m.tick == tick and m.name == "vision_server" for _, m in bus.got["LOCKSTEP_ACK"]), 5,
                     "the ack of tick %d" % tick)
            if tick % 3 == 0:
                ack_t = [t for t, m in bus.got["LOCKSTEP_ACK"] if m.tick == tick][0]
                fs = [t for t, m in bus.got["VISION_FREE_SPACE"] if m.frame == tick // 3]
                if not fs or fs[0] > ack_t:
                    late.append(tick)
        assert late == [], late
        assert len(bus.got["VISION_FREE_SPACE"]) == 4
    finally:
        out = stop(p)
    assert p.returncode == 0, out

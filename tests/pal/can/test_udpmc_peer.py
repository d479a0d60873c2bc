"""canbus and python-can's udp_multicast bus (python-can 4.6.1, hop limit 0) on one udpmc
bus: frames cross in both directions with nothing lost or changed; canbus stat counts a
10,000 frames/s load. CTest runs each test in its own network namespace (vcan-run --net-only).
"""
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import can
import pytest

from conftest import GROUP, PORT, UDPMC, Lines, candump_line, cansend_text, parse_stat_total, run, sample_frames

HERE = Path(__file__).parent
IP_RECVTTL, IP_PKTINFO = 12, 8  # linux/in.h; the socket module does not export them


@pytest.fixture
def pybus():
    bus = can.Bus(interface="udp_multicast", channel=GROUP, port=PORT, hop_limit=0, fd=False)
    assert bus._multicast._socket.getsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL) == 0
    yield bus
    bus.shutdown()


def to_msg(f):
    return can.Message(arbitration_id=f["id"], is_extended_id=f["ext"], is_remote_frame=f["rtr"],
                       is_error_frame=f["err"], dlc=f["dlc"], data=f["data"])


def from_msg(m):
    return {"id": m.arbitration_id, "ext": m.is_extended_id, "rtr": m.is_remote_frame, "err": m.is_error_frame,
            "dlc": m.dlc, "data": bytes(m.data)}


def wait_until_dump_hears(dump, pybus, sync_id=0x7FE):
    """Sends sync frames until canbus dump prints one, so it is surely listening."""
    for _ in range(100):
        pybus.send(can.Message(arbitration_id=sync_id, is_extended_id=False, data=b"\x55"))
        line = dump.line(timeout=0.1)
        if line is not None:
            assert line == f"  udpmc  {sync_id:03X}   [1]  55", line
            while dump.line(timeout=0.3) is not None:  # later sync frames
                pass
            return
    raise AssertionError("canbus dump never printed the sync frame")


def test_python_can_frames_reach_canbus_dump_unchanged(canbus, pybus):
    frames = sample_frames(errors=True)
    dump = Lines(canbus, "dump", UDPMC)
    try:
        wait_until_dump_hears(dump, pybus)
        for f in frames:
            pybus.send(to_msg(f))
        got = [dump.line(timeout=5) for _ in frames]
    finally:
        rc, rest, err = dump.stop()
    expected, indent = [], False
    for f in frames:
        expected.append(candump_line("udpmc", f, indent and not f["ext"]))
        indent = indent or (f["ext"] and not f["err"])
    assert got == expected
    assert rc == 0, err
    assert rest == ""


def test_canbus_send_frames_reach_python_can_unchanged(canbus, pybus):
    frames = sample_frames(errors=True)
    got, reader = collect(pybus)
    run(canbus, "send", UDPMC, *[cansend_text(f) for f in frames])
    reader.join()
    assert [from_msg(m) for m in got] == frames
    assert all(not m.is_fd and m.channel is None for m in got)


def collect(pybus, quiet=1.0):
    """Receives in a thread (python-can's socket buffer holds only ~250 datagrams)."""
    got = []

    def loop():
        while (m := pybus.recv(quiet)) is not None:
            got.append(m)

    t = threading.Thread(target=loop)
    t.start()
    return got, t


def test_canbus_gen_numbered_frames_all_reach_python_can_in_order(canbus, pybus):
    got, reader = collect(pybus)
    run(canbus, "gen", UDPMC, "--rate", "2000", "--count", "2000", "--id", "1ABCDE00", "--dlc", "8")
    reader.join()
    assert len(got) == 2000
    assert [struct.unpack("<Q", m.data)[0] for m in got] == list(range(2000))
    assert all(m.arbitration_id == 0x1ABCDE00 and m.is_extended_id for m in got)


def test_canbus_sends_with_ttl_zero_on_lo_only(canbus):
    """Every datagram canbus sends carries TTL 0 (never forwarded) and comes in on lo."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    s.bind(("", PORT))
    mreqn = socket.inet_aton(GROUP) + socket.inet_aton("0.0.0.0") + struct.pack("@i", socket.if_nametoindex("lo"))
    s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreqn)
    s.setsockopt(socket.IPPROTO_IP, IP_RECVTTL, 1)
    s.setsockopt(socket.IPPROTO_IP, IP_PKTINFO, 1)
    run(canbus, "send", UDPMC, "123#DEADBEEF", "12345678#R2")
    s.settimeout(2)
    for _ in range(2):
        data, anc, _, (src, _) = s.recvmsg(4096, 256)
        opts = {t: d for lvl, t, d in anc if lvl == socket.IPPROTO_IP}
        assert struct.unpack("@i", opts[socket.IP_TTL])[0] == 0
        ifindex = struct.unpack("@i", opts[IP_PKTINFO][:4])[0]
        assert socket.if_indextoname(ifindex) == "lo"
        assert src == "127.0.0.1"
    s.close()


def test_canbus_dump_filters_python_can_frames(canbus, pybus):
    dump = Lines(canbus, "dump", UDPMC, "7FE:7FF", "100:700", "00000042:9FFFFFFF")
    try:
        wait_until_dump_hears(dump, pybus)
        for ident, ext in [(0x123, False), (0x223, False), (0x1FF, False), (0x42, True), (0x42, False), (0x43, True)]:
            pybus.send(can.Message(arbitration_id=ident, is_extended_id=ext, data=b"\x01"))
        got = [dump.line(timeout=3) for _ in range(3)]
        assert dump.line(timeout=0.5) is None
    finally:
        dump.stop()
    assert got == ["  udpmc  123   [1]  01", "  udpmc  1FF   [1]  01", "  udpmc  00000042   [1]  01"]


def test_canbus_counts_malformed_datagrams_and_keeps_going(canbus, pybus):
    stat = Lines(canbus, "stat", UDPMC, "--interval", "0.1", "--count", "3", "--seconds", "20")
    assert stat.line(timeout=10) is not None  # stat is listening
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    for junk in (b"\xc1", b"", b"\x81\xa3dlc\x09", b"\x81\xa5colour\x01"):
        s.sendto(junk, (GROUP, PORT))
    for i in range(3):
        pybus.send(can.Message(arbitration_id=i, is_extended_id=False))
    rc, out, err = stat.finish(timeout=20)
    assert rc == 0, err
    total = parse_stat_total(out)
    assert (total["frames"], total["malformed"], total["dropped"]) == (3, 4, 0)


def stat_of_gen(canbus, rate, count, extra_gen=()):
    stat = Lines(canbus, "stat", UDPMC, "--interval", "0.25", "--count", str(count), "--seconds", "60")
    assert stat.line(timeout=10) is not None  # listening
    t0 = time.monotonic()
    g = run(canbus, "gen", UDPMC, "--rate", str(rate), "--count", str(count), *extra_gen, timeout=120)
    rc, out, err = stat.finish(timeout=90)
    assert rc == 0, err
    total = parse_stat_total(out)
    print(f"gen: {g.stderr.strip()}\nstat: {out.splitlines()[-1]}\nwall {time.monotonic() - t0:.2f} s")
    return total, g


def test_canbus_stat_counts_all_of_10000_frames_per_second(canbus):
    total, _ = stat_of_gen(canbus, 10000, 30000)
    assert total["frames"] == 30000
    assert total["malformed"] == 0 and total["dropped"] == 0
    assert 9500 <= total["rate"] <= 10500, total  # the sender's pace, from receive stamps (5%: loaded CI)
    # 8-byte frames with id 100 and a counter: 111..135 bits each, so 10 kframe/s is 2.2-2.7x 500 kbit/s
    assert 200 <= total["load"] <= 280, total


def test_canbus_throughput_unpaced(canbus):
    """Measures what udpmc carries between two canbus processes with the sender unpaced. On a
    loaded machine the receiver may fall behind; then the kernel's drop count (which arrives
    with the next datagram, here a final marker) must account for every missing frame."""
    stat = Lines(canbus, "stat", UDPMC, "--interval", "0.25", "--count", "100001", "--idle", "3", "--seconds", "60")
    assert stat.line(timeout=10) is not None
    g = run(canbus, "gen", UDPMC, "--rate", "0", "--count", "100000", timeout=120)
    time.sleep(0.5)
    run(canbus, "send", UDPMC, "7FF#")
    rc, out, err = stat.finish(timeout=90)
    assert rc == 0, err
    total = parse_stat_total(out)
    print(f"gen: {g.stderr.strip()}\nstat: {out.splitlines()[-1]}")
    assert total["frames"] + total["dropped"] == 100001, total
    assert total["malformed"] == 0
    assert total["frames"] >= 10000 and total["rate"] > 10000, total


def test_vectors_are_current():
    """udpmc_vectors.txt (the unit tests' reference) still matches the venv's python-can."""
    run(sys.executable, str(HERE / "make_udpmc_vectors.py"), "--check")

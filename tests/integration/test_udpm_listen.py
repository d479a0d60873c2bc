"""scripts/lib/udpm_listen.py, the launcher monitor's LCM listener, against python lcm's
own publishing: short and fragmented messages, unwanted channels, datagrams that are not
LCM. Runs in a network namespace of its own (CMake: scripts/netns-run)."""
import os
import socket
import struct
import sys
import time

import lcm

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts/lib"))
import udpm_listen  # noqa: E402

URL = "udpm://239.255.76.67:7667?ttl=0"


def collect(listener, got, n, timeout=3.0):
    end = time.monotonic() + timeout
    while len(got) < n and time.monotonic() < end:
        listener.spin(0.05)
    return got


def test_short_and_fragmented_messages_on_the_channels_asked_for():
    got = []
    li = udpm_listen.Listener(URL, {"HEALTH", "SIM_METRICS"}, lambda c, d: got.append((c, d)))
    lc = lcm.LCM(URL)
    big = bytes((i * 131) % 251 for i in range(200_000))
    lc.publish("HEALTH", b"short one")
    lc.publish("SIM_CLOCK", b"not asked for")
    lc.publish("SIM_METRICS", big)
    lc.publish("HEALTH", b"")
    collect(li, got, 3)
    assert got == [("HEALTH", b"short one"), ("SIM_METRICS", big), ("HEALTH", b"")]
    assert li.malformed == 0


def test_datagrams_that_are_not_lcm_are_counted_and_harmless():
    # Without the kernel filter: an LC02 datagram whose channel never ends is the parser's
    # to name (the filter drops it, as no channel of ours can match it).
    got = []
    li = udpm_listen.Listener(URL, {"HEALTH"}, lambda c, d: got.append((c, d)), kernel_filter=False)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    for junk in (b"xy", b"XXXXYYYYHEALTH\0", b"LC02\0\0\0\1" + b"H" * 80):
        s.sendto(junk, ("239.255.76.67", 7667))
    lcm.LCM(URL).publish("HEALTH", b"after the junk")
    collect(li, got, 1)
    assert got == [("HEALTH", b"after the junk")]
    assert li.malformed == 3


def test_a_url_not_udpm_is_refused_by_name():
    try:
        udpm_listen.Listener("file:///tmp/x.lcmlog", {"HEALTH"}, lambda c, d: None)
    except ValueError as e:
        assert "file:///tmp/x.lcmlog" in str(e)
    else:
        raise AssertionError("no error")


def test_the_kernel_keeps_other_channels_out():
    got = []
    li = udpm_listen.Listener(URL, {"HEALTH", "SIM_CLOCK"}, lambda c, d: got.append((c, d)))
    lc = lcm.LCM(URL)
    for _ in range(50):
        lc.publish("WHISKERS_FLO", b"another channel's message")
    lc.publish("SIM_CLOCK", b"ours")
    collect(li, got, 1)
    assert got == [("SIM_CLOCK", b"ours")]
    assert li.datagrams == 1


def _loop(program):
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    udpm_listen.attach_filter(rx, program)
    rx.settimeout(2.0)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    marker = b"MARKER, not LCM, long enough"

    def passes(d):
        tx.sendto(d, rx.getsockname())
        tx.sendto(marker, rx.getsockname())
        first = rx.recv(70000)
        if first == marker:
            return False
        assert rx.recv(70000) == marker
        return True
    return passes


def _short(ch, payload):
    return struct.pack(">II", udpm_listen.MAGIC_SHORT, 1) + ch + b"\0" + payload


def _first_fragment(ch, payload, no=0):
    head = struct.pack(">IIIIHH", udpm_listen.MAGIC_LONG, 2, 5000, 0, no, 4)
    return head + (ch + b"\0" if no == 0 else b"") + payload


def test_the_filter_passes_our_channels_whole_and_first_fragments_only():
    passes = _loop(udpm_listen.channel_filter({"ODOM", "SONAR_FLO", "A", "ABCDEFGH", "ABCDEX"}))
    p = b"p" * 40
    for ch in (b"ODOM", b"SONAR_FLO", b"A", b"ABCDEFGH"):
        assert passes(_short(ch, p)), ch
        assert passes(_first_fragment(ch, p)), ch
    for ch in (b"ODOMETRY", b"ODO", b"XODOM", b"SONAR_FL", b"AB", b"HEALTH"):
        assert not passes(_short(ch, p)), ch
        assert not passes(_first_fragment(ch, p)), ch
    assert passes(_first_fragment(b"", p, no=2))         # a later fragment
    assert passes(b"not LCM at all, but long enough")     # counted by the parser
    assert passes(_short(b"HEALTH", b""))                 # too short to judge
    # ends right after "ABCDEX\0", inside "ABCDEFGH": still judged by its own name
    assert passes(_first_fragment(b"ABCDEX", b""))


def test_the_can_bus_ports_are_kept_out_of_the_ephemeral_range():
    # scripts/netns-run reserves the robots' udpmc bus ports (scripts/lib/launch.py): a
    # socket given one as its own port made a bus's bind fail ("Address already in use").
    reserved = open("/proc/sys/net/ipv4/ip_local_reserved_ports").read().strip()
    assert "43113-43114" in reserved.split(","), reserved
    lo, hi = map(int, open("/proc/sys/net/ipv4/ip_local_port_range").read().split())
    socks = []
    try:
        for _ in range(500):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("0.0.0.0", 0))
            socks.append(s)
        ports = {s.getsockname()[1] for s in socks}
        assert lo <= min(ports) and max(ports) <= hi
        assert not ports & {43113, 43114}
    finally:
        for s in socks:
            s.close()

"""canbus against can-utils on a real kernel CAN stack. CTest runs each test through
scripts/vcan-run (vcan0 and vcan1 up; user-mode Linux when the host kernel has no CAN).
"""
import re
import socket
from pathlib import Path

from conftest import Lines, candump_line, cansend_text, parse_stat_total, run, sample_frames

SYNC = "7FE#55"
SYNC_LINE = "  vcan0  7FE   [1]  55"


def wait_listening(*procs):
    """cansend sync frames until each dump process has printed one (then it is surely bound)."""
    pending = list(procs)
    for _ in range(50):
        run("cansend", "vcan0", SYNC)
        pending = [p for p in pending if p.line(timeout=0.2) is None]
        if not pending:
            break
    assert not pending, "a dump never printed the sync frame"
    for p in procs:  # the surplus sync lines, if any
        while True:
            line = p.line(timeout=0.3)
            if line is None:
                break
            assert line.strip() == SYNC_LINE.strip()


def expected_lines(frames):
    out, indent = [], False
    for f in frames:
        out.append(candump_line("vcan0", f, indent and not f["ext"]))
        indent = indent or f["ext"]
    return out


def test_vcan0_is_a_real_vcan_device():
    detail = run("ip", "-d", "link", "show", "vcan0").stdout
    assert "link/can" in detail and "\n    vcan " in detail, detail
    assert Path("/sys/class/net/vcan0/type").read_text().strip() == "280"  # ARPHRD_CAN
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind(("vcan0",))
    s.close()


def test_canbus_send_is_seen_by_candump(canbus):
    frames = sample_frames(n_random=100)
    candump = Lines("candump", "vcan0")
    try:
        wait_listening(candump)
        run(canbus, "send", "socketcan:vcan0", *[cansend_text(f) for f in frames])
        got = [candump.line(timeout=5) for _ in frames]
    finally:
        candump.stop()
    assert got == expected_lines(frames)


def test_cansend_is_seen_by_canbus_dump_exactly_as_by_candump(canbus):
    frames = sample_frames(n_random=30)
    candump = Lines("candump", "vcan0")
    dump = Lines(canbus, "dump", "socketcan:vcan0")
    try:
        wait_listening(candump, dump)
        for f in frames:
            run("cansend", "vcan0", cansend_text(f))
        ours = [dump.line(timeout=5) for _ in frames]
        theirs = [candump.line(timeout=5) for _ in frames]
    finally:
        dump.stop()
        candump.stop()
    assert ours == theirs
    assert ours == expected_lines(frames)


def test_kernel_filters_pass_what_candump_filters_pass(canbus):
    filters = ["7FE:7FF", "100:700", "00000042:9FFFFFFF", "555~7FF"]
    frames = ["123#01", "223#02", "1FF#03", "00000042#04", "042#05", "00000043#06", "555#07", "556#08"]
    candump = Lines("candump", "vcan0," + ",".join(filters))
    dump = Lines(canbus, "dump", "socketcan:vcan0", *filters)
    try:
        wait_listening(candump, dump)
        run("cansend", "vcan0", "7FE#55")  # one more sync: both filters pass it
        for f in frames:
            run("cansend", "vcan0", f)
        ours = [dump.line(timeout=3) for _ in range(8)]
        theirs = [candump.line(timeout=3) for _ in range(8)]
        assert dump.line(timeout=0.5) is None, "canbus dump passed a frame candump's filters drop"
        assert candump.line(timeout=0.1) is None
    finally:
        dump.stop()
        candump.stop()
    assert ours == theirs
    # The filters are ORed; 555~7FF passes everything but 555, so only 555#07 is dropped.
    assert [l.split()[1] for l in ours] == ["7FE", "123", "223", "1FF", "00000042", "042", "00000043", "556"]


def test_canbus_stat_counts_every_frame_of_an_unpaced_cangen(canbus):
    stat = Lines(canbus, "stat", "socketcan:vcan0", "--interval", "0.25", "--count", "30000", "--seconds", "90")
    assert stat.line(timeout=10) is not None  # listening
    run("cangen", "vcan0", "-g", "0", "-n", "30000", timeout=90)  # random ids, lengths, data
    rc, out, err = stat.finish(timeout=90)
    assert rc == 0, err
    total = parse_stat_total(out)
    print(out.splitlines()[-1])
    assert total["frames"] == 30000 and total["dropped"] == 0 and total["malformed"] == 0, total
    # As fast as cangen goes in the guest (10k to 35k frames/s on these hosts, depending on
    # the host's timers): the rate is reported; the bound only says it was a burst, far
    # above the motor bus's 1,000 frames/s. The paced test below holds 10,000 frames/s.
    assert total["rate"] >= 5000, total


def test_canbus_stat_counts_a_paced_10000_frames_per_second(canbus):
    stat = Lines(canbus, "stat", "socketcan:vcan0", "--interval", "0.25", "--count", "30000", "--seconds", "90")
    assert stat.line(timeout=10) is not None
    g = run(canbus, "gen", "socketcan:vcan0", "--rate", "10000", "--count", "30000", timeout=90)
    rc, out, err = stat.finish(timeout=90)
    assert rc == 0, err
    total = parse_stat_total(out)
    print(g.stderr.strip(), "|", out.splitlines()[-1])
    assert total["frames"] == 30000 and total["dropped"] == 0, total
    # Every frame counted is the point; and stat's rate is the rate the frames really came at.
    # The generator is never above its pace; below it when the host stalls the guest, which
    # user-mode Linux on a busy 2-core host does a lot (seen: 9,9xx frames/s on a quiet host,
    # 8,020 and 6,328 beside the mission tests), so stat is held to what gen achieved.
    sent = re.search(r"sent (\d+) frames in ([\d.]+) s \((\d+) frames/s\)", g.stderr)
    assert sent, g.stderr
    gen_rate = float(sent.group(3))
    assert gen_rate <= 10500, g.stderr
    assert abs(total["rate"] - gen_rate) <= 0.05 * gen_rate, (total, g.stderr)


def test_auto_uses_socketcan_when_vcan0_exists(canbus):
    candump = Lines("candump", "vcan0")
    try:
        wait_listening(candump)
        p = run(canbus, "send", "auto:vcan0", "321#CAFE")
        assert candump.line(timeout=5) == "  vcan0  321   [2]  CA FE"
    finally:
        candump.stop()
    assert p.stderr == ""  # no fallback notice


def test_vcan1_is_a_separate_bus(canbus):
    dump = Lines(canbus, "dump", "socketcan:vcan1")
    try:
        for _ in range(50):
            run("cansend", "vcan1", "7FE#55")
            if dump.line(timeout=0.2) is not None:
                break
        while dump.line(timeout=0.3) is not None:
            pass
        run("cansend", "vcan0", "111#11")
        run("cansend", "vcan1", "222#22")
        assert dump.line(timeout=5) == "  vcan1  222   [1]  22"
    finally:
        dump.stop()


def test_lcm_gets_the_receive_buffer_it_asks_for():
    """LCM asks for a 4 MB receive buffer (recv_buf_size in the launcher's URL); the kernel
    grants at most net.core.rmem_max (and doubles it). User-mode Linux's own default is 208 KB,
    where a burst of camera frames overflows: vcan-run raises the guest's limit to the host's
    and at least 4 MB. Natively the host's limit stands."""
    asked = 4 * 1024 * 1024
    uml = "User Mode Linux" in Path("/proc/cpuinfo").read_text()
    rmem_max = int(Path("/proc/sys/net/core/rmem_max").read_text())
    if uml:
        assert rmem_max >= asked
        assert int(Path("/proc/sys/net/core/wmem_max").read_text()) >= asked
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, asked)
        assert s.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF) == 2 * min(asked, rmem_max)
    finally:
        s.close()

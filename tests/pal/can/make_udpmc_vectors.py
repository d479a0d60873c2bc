"""Writes udpmc_vectors.txt: datagrams produced (or rejected) by python-can 4.6.1's
udp_multicast codec, the reference our C++ codec is tested against byte for byte.

Run with the project venv: .venv/bin/python tests/pal/can/make_udpmc_vectors.py [--check]
--check compares against the committed file instead of writing it (the integration test
test_vectors_are_current does this, so the file cannot drift from python-can).
"""
import struct
import sys
from pathlib import Path

import can
import msgpack
from can.interfaces.udp_multicast.utils import pack_message, unpack_message

OUT = Path(__file__).with_name("udpmc_vectors.txt")


def cansend(m: can.Message) -> str:
    if m.is_error_frame:
        head = f"{m.arbitration_id | 0x20000000:08X}#"
    elif m.is_extended_id:
        head = f"{m.arbitration_id:08X}#"
    else:
        head = f"{m.arbitration_id:03X}#"
    if m.is_remote_frame:
        return head + f"R{m.dlc}"
    return head + m.data.hex().upper()


def encode_cases():
    data8 = bytes(range(0x11, 0x99, 0x11))
    cases = []
    for ident in (0x000, 0x07F, 0x080, 0x0FF, 0x100, 0x123, 0x7FF):
        cases.append(can.Message(arbitration_id=ident, is_extended_id=False, data=b"\xde\xad\xbe\xef"))
    for ident in (0x0, 0x800, 0xFFFF, 0x10000, 0x12345678, 0x1FFFFFFF):
        cases.append(can.Message(arbitration_id=ident, is_extended_id=True, data=data8))
    for n in range(9):
        cases.append(can.Message(arbitration_id=0x321, is_extended_id=False, data=data8[:n]))
    cases.append(can.Message(arbitration_id=0x0, is_extended_id=False, data=bytes(8)))
    cases.append(can.Message(arbitration_id=0x7FF, is_extended_id=False, data=b"\xff" * 8))
    for n in (0, 3, 8):
        cases.append(can.Message(arbitration_id=0x001, is_extended_id=False, is_remote_frame=True, dlc=n))
    cases.append(can.Message(arbitration_id=0x1ABCDEF0, is_extended_id=True, is_remote_frame=True, dlc=4))
    cases.append(can.Message(arbitration_id=0x080, is_extended_id=True, is_error_frame=True, data=bytes(8)))
    for ts in (1.5, 1712345678.123456, 2.0**-30):
        cases.append(can.Message(timestamp=ts, arbitration_id=0x123, is_extended_id=False, data=b"\x01"))
    return cases


def packb(d):
    return msgpack.packb(d, use_bin_type=True)


def base(**over):
    d = {"timestamp": 0.0, "arbitration_id": 0x123, "is_extended_id": False, "is_remote_frame": False,
         "is_error_frame": False, "channel": None, "dlc": 2, "data": b"\xab\xcd", "is_fd": False,
         "bitrate_switch": False, "error_state_indicator": False}
    d.update(over)
    return d


def without(key, **over):
    d = base(**over)
    del d[key]
    return d


def accept_cases():
    """Datagrams python-can accepts that are not what pack_message() writes."""
    rev = dict(reversed(list(base().items())))
    map16 = b"\xde\x00\x0b" + packb(base())[1:]
    f32 = packb(base()).replace(b"\xcb" + struct.pack(">d", 0.0), b"\xca" + struct.pack(">f", 0.0))
    return [
        ("keys in reverse order", packb(rev)),
        ("map16 header", map16),
        ("float32 timestamp", f32),
        ("int timestamp", packb(base(timestamp=7))),
        ("string timestamp (replaced on receipt)", packb(base(timestamp="x"))),
        ("channel as a string", packb(base(channel="vcan0"))),
        ("channel as an int", packb(base(channel=3))),
        ("data as a list of ints", packb(base(data=[0xAB, 0xCD]))),
        ("no dlc key: dlc from the data", packb(without("dlc"))),
        ("dlc nil: dlc from the data", packb(base(dlc=None))),
        ("no is_extended_id key: python-can defaults to extended", packb(without("is_extended_id"))),
        ("only an id", packb({"arbitration_id": 0x42})),
        ("empty map", packb({})),
        ("remote frame with data: python-can drops the data", packb(base(is_remote_frame=True, dlc=2))),
        ("is_rx key", packb(base(is_rx=True))),
        ("uint16 id for a small value", packb(base(arbitration_id=5)).replace(b"\xaearbitration_id\x05", b"\xaearbitration_id\xcd\x00\x05")),
        ("uint64 id", packb(base()).replace(b"\xaearbitration_id\xcd\x01\x23", b"\xaearbitration_id\xcf" + struct.pack(">Q", 0x123))),
        ("flags as 0/1 ints", packb(base(is_extended_id=0, is_fd=0))),
        ("flags nil", packb(base(is_remote_frame=None, is_error_frame=None))),
    ]


def reject_cases():
    good = packb(base())
    return [
        ("empty datagram", b""),
        ("not a map: an int", packb(5)),
        ("not a map: a list", packb([1, 2])),
        ("truncated in the middle", good[: len(good) // 2]),
        ("truncated by one byte", good[:-1]),
        ("trailing byte after the map", good + b"\x00"),
        ("reserved byte 0xc1", b"\x81\xa3dlc\xc1"),
        ("unknown key", packb(base(colour=1))),
        ("binary key", packb({b"dlc": 1})),
        ("int key", packb({1: 1})),
        ("standard id above 0x7FF", packb(base(arbitration_id=0x800))),
        ("extended id of 2^29", packb(base(arbitration_id=0x20000000, is_extended_id=True))),
        ("negative id", packb(base(arbitration_id=-1))),
        ("id as a string", packb(base(arbitration_id="123"))),
        ("dlc 9 on a classic frame", packb(base(dlc=9, data=bytes(9)))),
        ("dlc does not match the data", packb(base(dlc=3))),
        ("negative dlc", packb(base(dlc=-1))),
        ("dlc as a string", packb(base(dlc="2"))),
        ("data as a string", packb(base(data="ab"))),
        ("data list with 256", packb(base(data=[1, 256]))),
        ("remote and error at once", packb(base(is_remote_frame=True, is_error_frame=True, data=b""))),
        ("bitrate_switch on a classic frame", packb(base(bitrate_switch=True))),
        ("error_state_indicator on a classic frame", packb(base(error_state_indicator=True))),
        ("remote CAN FD frame", packb(base(is_remote_frame=True, is_fd=True, data=b""))),
        ("str8 length past the end", b"\x81\xd9\x10dlc"),
        ("bin32 length past the end", b"\x81\xa4data\xc6\xff\xff\xff\xff"),
        ("array32 of 4 billion items", b"\x81\xa4data\xdd\xff\xff\xff\xff"),
        ("map32 claiming 4 billion entries", b"\xdf\xff\xff\xff\xff"),
    ]


def strict_cases():
    """Datagrams python-can accepts only by Python's duck typing; no python-can sender writes them."""
    return [
        ("id as a float", packb(base(arbitration_id=1.0))),
        ("flag as a string", packb(base(is_extended_id="yes"))),
        ("flag as 2", packb(base(is_remote_frame=2, data=b""))),
    ]


def python_can_accepts(datagram: bytes) -> bool:
    try:
        unpack_message(datagram, replace={"timestamp": 1.0}, check=True)
        return True
    except Exception:
        return False


def lines():
    out = ["# Generated by make_udpmc_vectors.py from python-can " + can.__version__ +
           " and msgpack " + ".".join(map(str, msgpack.version)) + "; do not edit.",
           "# encode <cansend> <timestamp> <hex>: pack_message() output for that frame",
           "# accept <cansend> <hex> <what>: python-can decodes it to that frame",
           "# fd <hex> <what>: a valid CAN FD frame (classic buses drop it)",
           "# reject <hex> <what>: python-can's unpack_message(check=True) raises",
           "# strict <hex> <what>: python-can accepts it by duck typing, we reject it"]
    for m in encode_cases():
        d = pack_message(m)
        back = unpack_message(d, check=True)
        assert back.equals(m, timestamp_delta=None), (m, back)
        out.append(f"encode {cansend(m)} {m.timestamp!r} {d.hex()}")
    for what, d in accept_cases():
        m = unpack_message(d, replace={"timestamp": 0.0}, check=True)
        assert not m.is_fd
        out.append(f"accept {cansend(m)} {d.hex()} {what}")
    fd = packb(base(is_fd=True, dlc=12, data=bytes(12), bitrate_switch=True))
    assert python_can_accepts(fd)
    out.append(f"fd {fd.hex()} CAN FD frame with 12 bytes and bitrate switch")
    for what, d in reject_cases():
        assert not python_can_accepts(d), what
        out.append(f"reject {d.hex() or '-'} {what}")
    for what, d in strict_cases():
        assert python_can_accepts(d), what
        out.append(f"strict {d.hex()} {what}")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    text = lines()
    if "--check" in sys.argv:
        if OUT.read_text() != text:
            sys.exit(f"{OUT} differs from what python-can {can.__version__} produces now; rerun {__file__}")
        print(f"{OUT.name} matches python-can {can.__version__}")
    else:
        OUT.write_text(text)
        print(f"wrote {OUT} ({text.count(chr(10))} lines)")

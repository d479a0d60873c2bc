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

#!/usr/bin/env python3
"""exec user-mode Linux so that it cannot use the host's XSAVE register area.

Debian 12's UML (6.1) writes a fixed-size XSAVE buffer with PTRACE_SETREGSET; on hosts with
AMX the kernel demands the full (~11 KB) size and refuses with EFAULT, so the first guest
process dies ("userspace - ptrace set fp regs failed, errno = 14", kernel panic). A seccomp
filter makes UML's probe PTRACE_GETREGSET(NT_X86_XSTATE) fail with EIO; UML then falls back
to PTRACE_GETFPREGS/SETFPREGS (the 512-byte FXSAVE area), which works everywhere. Guests must
then avoid AVX (vcan-run sets GLIBC_TUNABLES accordingly), since only x87/SSE state is
switched reliably.

usage: uml-launch.py PROGRAM ARGS...
"""
import ctypes
import errno
import os
import struct
import sys

PR_SET_NO_NEW_PRIVS = 38
PR_SET_SECCOMP = 22
SECCOMP_MODE_FILTER = 2
AUDIT_ARCH_X86_64 = 0xC000003E
NR_PTRACE = 101
PTRACE_GETREGSET = 0x4204
NT_X86_XSTATE = 0x202

BPF_LD_W_ABS, BPF_JEQ_K, BPF_RET_K = 0x20, 0x15, 0x06
RET_ALLOW = 0x7FFF0000
RET_ERRNO_EIO = 0x00050000 | errno.EIO


def stmt(code, k):
    return struct.pack("=HBBI", code, 0, 0, k)


def jeq(k):  # next instruction if equal, else skip it (it is the ALLOW return)
    return struct.pack("=HBBI", BPF_JEQ_K, 1, 0, k)


# struct seccomp_data: nr @0, arch @4, instruction_pointer @8, args[6] @16 (8 bytes each)
PROGRAM = [
    stmt(BPF_LD_W_ABS, 4), jeq(AUDIT_ARCH_X86_64), stmt(BPF_RET_K, RET_ALLOW),
    stmt(BPF_LD_W_ABS, 0), jeq(NR_PTRACE), stmt(BPF_RET_K, RET_ALLOW),
    stmt(BPF_LD_W_ABS, 16), jeq(PTRACE_GETREGSET), stmt(BPF_RET_K, RET_ALLOW),
    stmt(BPF_LD_W_ABS, 32), jeq(NT_X86_XSTATE), stmt(BPF_RET_K, RET_ALLOW),
    stmt(BPF_RET_K, RET_ERRNO_EIO),
]


class SockFprog(ctypes.Structure):
    _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.c_void_p)]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if os.uname().machine != "x86_64":
        os.execvp(sys.argv[1], sys.argv[1:])
    libc = ctypes.CDLL(None, use_errno=True)
    code = ctypes.create_string_buffer(b"".join(PROGRAM))
    prog = SockFprog(len(PROGRAM), ctypes.addressof(code))
    if libc.prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
        sys.exit("uml-launch: prctl(PR_SET_NO_NEW_PRIVS): " + os.strerror(ctypes.get_errno()))
    if libc.prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, ctypes.byref(prog), 0, 0) != 0:
        sys.exit("uml-launch: prctl(PR_SET_SECCOMP): " + os.strerror(ctypes.get_errno()))
    os.execvp(sys.argv[1], sys.argv[1:])


if __name__ == "__main__":
    main()

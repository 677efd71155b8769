# SPDX-License-Identifier: Apache-2.0
"""`lcp bus up [IFACE]`: create and raise a virtual CAN interface on a kernel with CAN."""

from __future__ import annotations

import errno
import socket
import subprocess
import sys


def kernel_has_can() -> bool:
    """True when this kernel offers SocketCAN (a CAN_RAW socket can be opened)."""
    try:
        s = socket.socket(socket.PF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    except OSError as e:
        if e.errno in (errno.EAFNOSUPPORT, errno.EPROTONOSUPPORT):
            return False
        raise
    s.close()
    return True


def iface_up(iface: str) -> bool:
    r = subprocess.run(["ip", "-o", "link", "show", iface], capture_output=True, text=True)
    return r.returncode == 0 and ("state UP" in r.stdout or ",UP" in r.stdout or "<UP" in r.stdout)


def bus_up(iface: str = "vcan0") -> tuple[bool, str]:
    """Create (if needed) and raise IFACE as a vcan device. Returns (ok, message)."""
    if not kernel_has_can():
        return False, (
            "this kernel has no CAN support (socket(PF_CAN) fails with EAFNOSUPPORT); "
            "use `tools/lcp vm -- CMD` to run CMD in a VM with a real vcan0"
        )
    if iface_up(iface):
        return True, f"{iface} is already up"
    exists = subprocess.run(["ip", "link", "show", iface], capture_output=True).returncode == 0
    if not exists:
        subprocess.run(["modprobe", "vcan"], capture_output=True)
        r = subprocess.run(["ip", "link", "add", "dev", iface, "type", "vcan"], capture_output=True, text=True)
        if r.returncode != 0:
            err = r.stderr.strip()
            if "Operation not permitted" in err:
                return False, f"creating {iface} needs CAP_NET_ADMIN (run as root): {err}"
            if "Unknown device type" in err:
                return False, f"the kernel has CAN but no vcan driver (modprobe vcan failed): {err}"
            return False, f"ip link add dev {iface} type vcan failed: {err}"
    r = subprocess.run(["ip", "link", "set", "up", iface], capture_output=True, text=True)
    if r.returncode != 0:
        err = r.stderr.strip()
        if "Operation not permitted" in err:
            return False, f"raising {iface} needs CAP_NET_ADMIN (run as root): {err}"
        return False, f"ip link set up {iface} failed: {err}"
    return True, f"{iface} is up"


def main(args) -> int:
    if args.action == "up":
        ok, msg = bus_up(args.iface)
        print(f"lcp bus: {msg}", file=sys.stdout if ok else sys.stderr)
        return 0 if ok else 1
    if args.action == "status":
        has = kernel_has_can()
        print(f"kernel CAN: {'yes' if has else 'no'}; {args.iface}: {'up' if has and iface_up(args.iface) else 'down/absent'}")
        return 0
    return 2

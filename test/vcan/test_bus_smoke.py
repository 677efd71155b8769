# SPDX-License-Identifier: Apache-2.0
"""Bus smoke test: can-utils and python-can exchange frames both ways on a real vcan0."""

from __future__ import annotations

import subprocess
import time

import can


def test_kernel_and_link(vcan0: str) -> None:
    kernel = subprocess.run(["uname", "-r"], capture_output=True, text=True, check=True).stdout.strip()
    link = subprocess.run(["ip", "-details", "link", "show", vcan0], capture_output=True, text=True, check=True).stdout
    print(f"\nkernel: {kernel}\n{link}")
    assert "vcan" in link and "UP" in link


def test_cansend_to_python_can(vcan0: str) -> None:
    with can.Bus(interface="socketcan", channel=vcan0, receive_own_messages=False) as b:
        subprocess.run(["cansend", vcan0, "123#DEADBEEF"], check=True)
        msg = b.recv(timeout=5.0)
    assert msg is not None
    assert msg.arbitration_id == 0x123 and bytes(msg.data) == bytes.fromhex("DEADBEEF")


def test_python_can_to_candump(vcan0: str) -> None:
    dump = subprocess.Popen(["candump", "-L", "-n", "1", f"{vcan0},321:7FF"], stdout=subprocess.PIPE, text=True)
    try:
        # candump cannot say when it has bound its socket: send until it has seen one
        # frame and exited (-n 1), bounded, instead of guessing a start-up time.
        with can.Bus(interface="socketcan", channel=vcan0) as b:
            deadline = time.monotonic() + 60.0
            while dump.poll() is None and time.monotonic() < deadline:
                b.send(can.Message(arbitration_id=0x321, data=b"\x01\x02\x03", is_extended_id=False))
                try:
                    dump.wait(timeout=0.2)
                except subprocess.TimeoutExpired:
                    pass
        out, _ = dump.communicate(timeout=10)
    finally:
        dump.kill()
    print(out)
    assert "321#010203" in out

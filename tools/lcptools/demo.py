# SPDX-License-Identifier: Apache-2.0
"""`lcp demo`: the main job on an embedded default.

Builds, brings up vcan0 (the host's when the kernel has CAN, else inside the VM),
starts lcp-ecu on vcan0 in bus-clocked mode, drives it in closed loop with the paper's
Fig. 12 scenarios and prints what the planner chose. See README.md.
"""

from __future__ import annotations

import argparse
import subprocess
import textwrap
import sys
from pathlib import Path

from lcptools import bus, evaluate, vm
from lcptools.paths import ROOT, VENV_PYTHON
from lcptools.secoc import add_secoc_argument, key_ok


def run(args) -> int:
    if not key_ok("lcp demo", args.secoc_key):
        return 2
    print("lcp demo: building (release)", flush=True)
    if subprocess.run(["cmake", "--preset", "release", "-Wno-dev"], cwd=ROOT, stdout=subprocess.DEVNULL).returncode:
        return 1
    if subprocess.run(["cmake", "--build", "--preset", "release"], cwd=ROOT, stdout=subprocess.DEVNULL).returncode:
        print("lcp demo: build failed (run `cmake --build --preset release` to see why)", file=sys.stderr)
        return 1
    inner = [str(VENV_PYTHON), "-m", "lcptools.demo_inner", "--out", str(args.out), "--preset", "release"]
    if args.secoc_key:
        inner += ["--secoc-key", str(Path(args.secoc_key).resolve())]
    if bus.kernel_has_can():
        ok, msg = bus.bus_up("vcan0")
        print(f"lcp demo: {msg}")
        if not ok:
            return 1
        return subprocess.run(inner, cwd=ROOT).returncode
    print("lcp demo: this kernel has no CAN: running on a real vcan0 inside a VM (boots in ~10 s)", flush=True)
    try:
        return vm.run(inner, timeout_s=args.timeout, cwd=ROOT)
    except vm.VmError as e:
        print(f"lcp demo: {e}", file=sys.stderr)
        return 1


def add_parser(sub) -> None:
    p = sub.add_parser("demo", help="run lcp-ecu on vcan0 against the paper's Fig. 12 scenarios (README command 1)",
                       description=__doc__ + "\n" + textwrap.fill(evaluate.LEGEND, 88),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(ROOT / "out" / "demo"), help="folder for results and plots (default out/demo)")
    p.add_argument("--timeout", type=float, default=900.0, help="hard limit of the VM run, seconds")
    add_secoc_argument(p)
    p.set_defaults(func=run)

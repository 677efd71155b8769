# SPDX-License-Identifier: Apache-2.0
"""`lcp secoc`: keys and figures of the input authentication (docs/secoc.md)."""

from __future__ import annotations

import argparse
import sys
from typing import Any


def _keygen(args: Any) -> int:
    from lcptools.secoc import SecocError, write_key

    try:
        p = write_key(args.file)
    except (SecocError, OSError) as e:
        print(f"lcp secoc keygen: {e}", file=sys.stderr)
        return 2
    print(f"lcp secoc: wrote a new 128-bit key to {p} (mode 600)")
    return 0


def _busload(args: Any) -> int:
    from lcptools.dbc import BITRATE_BPS, FRAMES_PER_CYCLE, bus_load, database, frame_bits

    rows = []
    for m in database().messages:
        k = FRAMES_PER_CYCLE.get(m.name, 1)
        rate = k * 1000.0 / float(m.cycle_time or 0)
        rows.append((m.name, k, int(m.cycle_time or 0), rate * frame_bits(m.length, True) / BITRATE_BPS))
    secoc = sum(r[3] for r in rows if "SECOC" in r[0])
    if args.verbose:
        for name, k, cyc, share in sorted(rows, key=lambda r: -r[3]):
            print(f"  {name:18s} {k} x every {cyc:4d} ms  {100 * share:6.3f} %")
    worst, nominal = bus_load(True), bus_load(False)
    print(f"bus load at {BITRATE_BPS // 1000} kbit/s: {100 * nominal:.1f} % nominal, {100 * worst:.1f} % with "
          f"worst-case bit stuffing ({100 * secoc:.1f} % of it SecOC); budget 40 %")
    return 0 if worst <= 0.40 else 1


def add_parser(sub: Any) -> None:
    p = sub.add_parser("secoc", help="input authentication: make a key, print the bus load (docs/secoc.md)",
                       description="Input authentication in the style of AUTOSAR SecOC (docs/secoc.md). "
                       "keygen FILE writes a new random 128-bit key file (mode 600) for --secoc-key and "
                       "lcp-ecu's secoc.key_file; busload prints the bus load of every DBC frame at its "
                       "cycle time (exit 1 above the 40 % budget).",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    s = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    k = s.add_parser("keygen", help="write a new random key file (mode 600; an existing file is kept)")
    k.add_argument("file")
    k.set_defaults(func=_keygen)
    b = s.add_parser("busload", help="bus load of the DBC's frames at 500 kbit/s (worst-case stuffing)")
    b.add_argument("-v", "--verbose", action="store_true", help="one line per message")
    b.set_defaults(func=_busload)

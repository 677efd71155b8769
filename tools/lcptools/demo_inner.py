# SPDX-License-Identifier: Apache-2.0
"""The demo's inside (runs where vcan0 is: on the host or in the VM).

Starts lcp-ecu on vcan0 in bus-clocked mode for each of the paper's two Fig. 12
scenarios, drives it in closed loop over SocketCAN, shows a few real frames from
candump, prints the metric table with the behaviour chosen, writes plots and JSON.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

from lcptools import jsonio
from lcptools import evaluate, plots, runcmd
from lcptools.paths import ROOT

SCENARIOS = ["fig12a_wait.yaml", "fig12b_accelerate.yaml"]


def main() -> int:
    ap = argparse.ArgumentParser(prog="lcp demo (inner)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--preset", default="release")
    ap.add_argument("--iface", default="vcan0")
    ap.add_argument("--secoc-key", default=None, help="authenticate the input frames (docs/secoc.md)")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    kernel = subprocess.run(["uname", "-r"], capture_output=True, text=True).stdout.strip()
    print(f"lcp demo: kernel {kernel}, bus {a.iface}"
          + (", inputs authenticated (SecOC)" if a.secoc_key else ""), flush=True)
    results = []
    for i, name in enumerate(SCENARIOS):
        path = ROOT / "tools" / "scenarios" / name
        dump = None
        if i == 0:  # show what goes over the bus: the first frames of the first run
            # What candump sees once it is up (the run itself waits for lcp-ecu's readiness;
            # a late candump only shows later frames).
            dump = subprocess.Popen(["candump", "-n", "24", "-t", "z", a.iface], stdout=subprocess.PIPE, text=True)
        t0 = time.monotonic()
        run = runcmd.run_one(path, "socketcan", a.iface, a.preset, progress=True, secoc_key=a.secoc_key)
        m = evaluate.evaluate(run)
        m["plots"] = [str(p) for p in plots.plot_run(run, out)]
        (out / f"{m['scenario']}.json").write_text(jsonio.dumps(m, indent=2))
        results.append(m)
        print(f"lcp demo: {m['scenario']}: {len(run.rows)} ticks in lockstep over {a.iface} in "
              f"{time.monotonic() - t0:.1f} s; first behaviour: {m['first_behaviour']}", flush=True)
        if dump is not None:
            try:
                text, _ = dump.communicate(timeout=10)
                print("lcp demo: first frames on the bus (candump):")
                print("\n".join("    " + ln for ln in text.splitlines()))
            except subprocess.TimeoutExpired:
                dump.kill()
    print()
    print(evaluate.table(results))
    print()
    for m in results:
        start = "-" if m["lane_change_start_s"] is None else f"{m['lane_change_start_s']:.2f}"
        done = "-" if m["complete_s"] is None else f"{m['complete_s']:.2f}"
        print(f"  {m['scenario']}: chose {m['first_behaviour']}, lane change started at {start} s, "
              f"complete at {done} s, {'PASS' if m['passed'] else 'FAIL'}")
    print(f"\nlcp demo: plots and metrics in {out}")
    return 0 if all(m["passed"] for m in results) else 1


if __name__ == "__main__":
    sys.exit(main())

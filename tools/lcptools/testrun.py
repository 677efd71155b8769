# SPDX-License-Identifier: Apache-2.0
"""`lcp test`: build with warnings as errors and run every test there is.

Stages (each one reported with its time, none silently skipped):
  1. dev build (Debug, -Werror) and its cmocka suite through ctest;
  2. asan build (ASan + UBSan) and the same suite;
  3. objects8 build (LCP_MAX_OBJECTS=8, lib/ and its tests) and its suite;
  4. lib/ as a package: LCP_LIB_ONLY build without Python, install, and an
     out-of-tree consumer through find_package(lcp) and pkg-config;
  5. cortex-m4f cross build of lib/ (arm-none-eabi-gcc), sizes printed;
  6. coverage build (gcov) and its cmocka suite;
  7. pytest natively (test/py: codec differential, DBC, stream mode, tools, faults,
     the SUMO bridge and the campaign engines incl. a local Ray), lcp-ecu from the
     coverage build;
  8. the SUMO smoke campaign (`lcp sweep tools/campaigns/smoke.yaml`, its criteria);
  9. pytest on a real vcan0 (test/vcan): the host's when the kernel has CAN, else
     inside the VM of `lcp vm` (booted once for the whole step), coverage build too;
 10. the coverage gate (lib/ lines 95 % branches 95 %, firmware_sim/ 90 % / 80 %);
 11. libFuzzer: each target 60 s ($LCP_FUZZ_SECONDS), saved crash inputs replayed;
 12. cppcheck + MISRA C:2012 against tools/misra_deviations.txt (`lcp lint`).
It ends with one line `N passed, N failed`; the exit code is 0 only when nothing failed.
LCP_TEST_LOAD=N runs N busy processes alongside (the loaded-machine mode).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from lcptools import bus, m4, vm
from lcptools.paths import BUILD, ROOT, VENV_PYTHON


@dataclass
class Tally:
    passed: int = 0
    failed: int = 0
    notes: list[str] = field(default_factory=list)

    stage_t0: float = 0.0

    def start(self, title: str) -> None:
        _say(title)
        self.stage_t0 = time.monotonic()

    def add(self, step: str, passed: int, failed: int, note: str = "") -> None:
        self.passed += passed
        self.failed += failed
        took = time.monotonic() - self.stage_t0 if self.stage_t0 else 0.0
        self.notes.append(f"{step}: {passed} passed, {failed} failed{(' - ' + note) if note else ''} ({took:.0f} s)")


def _say(msg: str) -> None:
    print(f"\n=== lcp test: {msg}", flush=True)


def _run(argv: list[str], **kw) -> int:
    print("$ " + " ".join(str(a) for a in argv), flush=True)
    return subprocess.run(argv, cwd=ROOT, **kw).returncode


def _build(preset: str) -> bool:
    if _run(["cmake", "--preset", preset, "-Wno-dev"], stdout=subprocess.DEVNULL) != 0:
        return False
    return _run(["cmake", "--build", "--preset", preset, "--", "-k", "0"]) == 0


_CTEST_RE = re.compile(r"(\d+)% tests passed, (\d+) tests? failed out of (\d+)")


_CMOCKA_RE = re.compile(r"^\d+: \[  (PASSED|FAILED)  \] \d+ test")


def _ctest(preset: str, tally: Tally, step: str) -> None:
    r = subprocess.run(["ctest", "--preset", preset, "-V"], cwd=ROOT, capture_output=True, text=True)
    # Each cmocka executable's own summary, then ctest's; everything when something failed.
    lines = r.stdout.splitlines()
    failed_run = "tests failed out of" in r.stdout and not re.search(r" 0 tests failed out of", r.stdout)
    for ln in lines:
        if failed_run or _CMOCKA_RE.match(ln) or "tests passed" in ln or "Test #" in ln or ln.startswith("The following"):
            print(ln)
    sys.stdout.write(r.stderr[-2000:])
    m = _CTEST_RE.search(r.stdout)
    if not m:
        tally.add(step, 0, 1, "ctest printed no summary")
        return
    failed, total = int(m.group(2)), int(m.group(3))
    cases = 0
    for ln in lines:
        mm = re.search(r"\] (\d+) test", ln) if _CMOCKA_RE.match(ln) else None
        if mm is not None:
            cases += int(mm.group(1))
    tally.add(step, total - failed, failed, f"{cases} cmocka cases inside")


def _junit_counts(path: Path) -> tuple[int, int, int]:
    """(passed, failed, skipped) from a pytest junit XML file."""
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else list(root)
    tests = failures = errors = skipped = 0
    for s in suites:
        tests += int(s.get("tests", 0))
        failures += int(s.get("failures", 0))
        errors += int(s.get("errors", 0))
        skipped += int(s.get("skipped", 0))
    return tests - failures - errors - skipped, failures + errors, skipped


def _pytest(args: list[str], junit: Path, tally: Tally, step: str, runner=None) -> None:
    junit.unlink(missing_ok=True)
    cmd = [str(VENV_PYTHON), "-m", "pytest", "-q", "-rfEs", f"--junitxml={junit}", *args]
    if runner is None:
        rc = _run(cmd)
    else:
        rc = runner(cmd)
    if not junit.exists():
        tally.add(step, 0, 1, f"pytest wrote no report (exit {rc})")
        return
    p, f, s = _junit_counts(junit)
    if s:
        # A skipped test is not a pass: report it as a failure so nothing hides.
        tally.add(step, p, f + s, f"{s} skipped (counted as failed)")
    elif p == 0 and f == 0:
        tally.add(step, 0, 1, "no test ran")
    else:
        tally.add(step, p, f)


def _vcan_step(tally: Tally, args) -> None:
    junit = BUILD / "pytest-vcan.xml"
    # -rP shows what the passing bus tests printed (kernel, `ip -details link show vcan0`).
    targets = ["-rP", "test/vcan"] + (["-k", args.k] if args.k else [])
    if bus.kernel_has_can():
        ok, msg = bus.bus_up("vcan0")
        print(f"lcp test: host kernel has CAN; {msg}")
        if not ok:
            tally.add("vcan (host)", 0, 1, msg)
            return
        _pytest(targets, junit, tally, "vcan (host)")
        return
    print("lcp test: this kernel has no CAN: running the SocketCAN tests in the VM (one boot)")

    def in_vm(cmd: list[str]) -> int:
        try:
            return vm.run(cmd, timeout_s=args.vm_timeout, cwd=ROOT)
        except vm.VmError as e:
            print(f"lcp test: the VM could not run the SocketCAN tests: {e}", flush=True)
            return 125

    _pytest(targets, junit, tally, "vcan (VM)", runner=in_vm)


def _start_load(n: int) -> list[subprocess.Popen]:
    """LCP_TEST_LOAD=N: N busy processes occupy the cores for the whole run, as on a
    shared machine; every wait in the suite must hold up under it."""
    if n <= 0:
        return []
    print(f"lcp test: LCP_TEST_LOAD={n}: {n} busy processes run alongside", flush=True)
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]


def run(args) -> int:
    t0 = time.monotonic()
    tally = Tally()
    os.environ.setdefault("LCP_ROOT", str(ROOT))
    try:
        load = _start_load(int(os.environ.get("LCP_TEST_LOAD", "0") or 0))
    except ValueError:
        print("lcp test: LCP_TEST_LOAD must be a whole number", file=sys.stderr)
        return 2
    try:
        return _run_stages(args, tally, t0)
    finally:
        for p in load:
            p.kill()
            p.wait()


def _run_stages(args, tally: Tally, t0: float) -> int:

    tally.start("dev build (-Werror) + cmocka unit tests")
    if _build("dev"):
        _ctest("dev", tally, "ctest dev")
    else:
        tally.add("dev build", 0, 1, "build failed")

    if not args.quick:
        tally.start("asan/ubsan build + cmocka unit tests")
        if _build("asan"):
            _ctest("asan", tally, "ctest asan")
        else:
            tally.add("asan build", 0, 1, "build failed")

        tally.start("objects8 build (LCP_MAX_OBJECTS=8) + cmocka unit tests")
        if _build("objects8"):
            _ctest("objects8", tally, "ctest objects8")
        else:
            tally.add("objects8 build", 0, 1, "build failed")

        tally.start("lib/ as a package: install + find_package(lcp) / pkg-config consumer")
        rc = _run(["cmake", f"-DSRC={ROOT}", f"-DWORK={BUILD / 'consumer'}", "-P",
                   str(ROOT / "test" / "cmake" / "consumer_test.cmake")])
        tally.add("lib package consumer", 2 if rc == 0 else 0, 0 if rc == 0 else 1)

    # Not skipped by --quick: test/py/test_real_types.py needs these builds.
    tally.start("real types: float host build, Cortex-M4F images (float and double) for QEMU mps2-an386")
    for preset in ("float", "cortex-m4f", "cortex-m4f-double"):
        if _build(preset):
            if preset.startswith("cortex"):
                lib = BUILD / preset / "lib" / "liblcp.a"
                r = subprocess.run(["arm-none-eabi-size", "-t", str(lib)], capture_output=True, text=True)
                print(f"{preset}: " + (r.stdout.strip().splitlines()[-1] if r.stdout else r.stderr))
                try:
                    fp = m4.footprint("float" if preset == "cortex-m4f" else "double")
                    print(f"{preset}: planner linked (public API, --gc-sections): .text {fp['text']} B "
                          f"({', '.join(f'{k} {v}' for k, v in fp['by_archive'].items())})")
                except m4.M4Error as e:
                    print(f"{preset}: planner linked: not measured: {e}")
            tally.add(f"{preset} build", 1, 0)
        else:
            tally.add(f"{preset} build", 0, 1, "build failed")

    covered = False
    if not args.quick:
        tally.start("coverage build (gcov) + cmocka unit tests")
        for gcda in (BUILD / "coverage").rglob("*.gcda"):
            gcda.unlink()
        if _build("coverage"):
            _ctest("coverage", tally, "ctest coverage")
            covered = True
            os.environ["LCP_ECU_PRESET"] = "coverage"  # the Python and vcan0 tests count too
        else:
            tally.add("coverage build", 0, 1, "build failed")

    tally.start("pytest (native)")
    native = ["test/py"] + (["-k", args.k] if args.k else [])
    _pytest(native, BUILD / "pytest-native.xml", tally, "pytest native")

    if not args.k:
        tally.start("SUMO co-simulation: smoke campaign (lcp sweep tools/campaigns/smoke.yaml)")
        rc = _run([str(VENV_PYTHON), "-m", "lcptools", "sweep", str(ROOT / "tools" / "campaigns" / "smoke.yaml"),
                   "--fresh", "--no-plots", "--out", str(BUILD / "sweep-smoke")])
        tally.add("SUMO smoke campaign", 1 if rc == 0 else 0, 0 if rc == 0 else 1,
                  "" if rc == 0 else f"lcp sweep exit {rc} (criteria missed or an episode failed)")

    tally.start("pytest on a real vcan0")
    _vcan_step(tally, args)
    os.environ.pop("LCP_ECU_PRESET", None)

    if covered and not args.k:
        tally.start("coverage gate")
        from lcptools import coverage

        res = coverage.measure(out=BUILD / "coverage-report")
        print(coverage.table(res))
        print(f"report: {BUILD / 'coverage-report' / 'index.html'}")
        bad = coverage.gate(res)
        tally.add("coverage gate", 0 if bad else 1, 1 if bad else 0, "; ".join(bad))

    if not args.quick:
        from lcptools import fuzz, lint

        seconds = float(os.environ.get("LCP_FUZZ_SECONDS", "60"))
        tally.start(f"libFuzzer: {len(fuzz.TARGETS)} targets x {seconds:.0f} s")
        if fuzz.build():
            for fr in fuzz.run_all(seconds):
                print(f"fuzz_{fr.target}: {'ok' if fr.ok else 'FAILED'} in {fr.seconds:.0f} s - {fr.detail}", flush=True)
                tally.add(f"fuzz_{fr.target}", 1 if fr.ok else 0, 0 if fr.ok else 1, f"{fr.runs} runs")
        else:
            tally.add("fuzz build", 0, 1, "build failed")

        tally.start("static analysis: cppcheck + MISRA C:2012")
        res_l = lint.run()
        for ln in res_l.other + res_l.undeviated + res_l.stale:
            print(f"lcp lint: {ln}")
        n_bad = len(res_l.other) + len(res_l.undeviated) + len(res_l.stale)
        tally.add("cppcheck/MISRA", 0 if n_bad else 1, 1 if n_bad else 0,
                  f"{sum(res_l.findings.values())} findings under {len(res_l.findings)} deviated rule/room pairs")

    print("\n=== lcp test: summary")
    for n in tally.notes:
        print("  " + n)
    print(f"  ({time.monotonic() - t0:.0f} s)")
    print(f"{tally.passed} passed, {tally.failed} failed", flush=True)
    return 0 if tally.failed == 0 else 1


def add_parser(sub) -> None:
    p = sub.add_parser(
        "test", help="build (warnings as errors) and run every test: cmocka, pytest, SocketCAN on vcan0, coverage "
        "gate, libFuzzer, cppcheck+MISRA",
        description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter,
    )
    p.add_argument("-k", default=None, help="only pytest tests matching this expression (cmocka always run)")
    p.add_argument("--quick", action="store_true", help="skip the asan, objects8, package, coverage, fuzz and lint stages")
    p.add_argument("--vm-timeout", type=float, default=900.0, help="hard limit for the VM step in seconds")
    p.set_defaults(func=run)

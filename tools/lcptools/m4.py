# SPDX-License-Identifier: Apache-2.0
"""The emulated target: lcp_m4_bench on QEMU mps2-an386 (a Cortex-M4 with FPU).

The image (test/bench/m4, built by the cortex-m4f / cortex-m4f-double presets) runs the
bench_tick sequences bare-metal with semihosting. Instructions are counted by a QEMU TCG
plugin of ours (test/bench/m4/insn_count_plugin.c) between marker functions around each
planner tick; the same plugin under qemu-x86_64 on the host twin of the image is
checked against valgrind's callgrind (counting_check). Time on the target is derived,
not measured: instructions x cycles per instruction / clock, with the assumption stated.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lcptools.paths import BUILD, ROOT

#: Cross presets of the two real types, and the host presets of the twins.
TARGET_PRESET = {"float": "cortex-m4f", "double": "cortex-m4f-double"}
HOST_PRESET = {"float": "float", "double": "release"}
SEQS = ("idle", "wait", "adjust", "motion", "abort")
CLOCK_MHZ = 168.0
#: Cortex-M4 cycles per instruction assumed for the ms figures: single-cycle ALU and
#: FPU add/mul, 2-cycle loads, 14-cycle divide/sqrt, 1-3 cycle branches; ~1.25 on
#: zero-wait-state memory (an assumption, not a measurement: QEMU has no timing).
CPI = 1.25
#: Issue 12's budgets (32 objects, float build).
BUDGET_WORST_INSNS = 1.34e6
BUDGET_IDLE_MEDIAN_INSNS = 0.27e6
BUDGET_STACK_BYTES = 8192
BUDGET_TEXT_BYTES = 96 * 1024
QEMU_ARM = "qemu-system-arm"
QEMU_X86 = "qemu-x86_64"


class M4Error(RuntimeError):
    """A build, a tool or the emulated program failed; the message says which and why."""


@dataclass
class Series:
    """One sequence x object count: the program's JSON line and the plugin's counts."""
    info: dict[str, Any]
    counts: list[int]       # instructions of each kept tick
    total_insns: int        # instructions of every tick of the series, kept or not

    def figures(self) -> dict[str, Any]:
        c = sorted(self.counts)
        n = len(c)
        out = dict(self.info)
        if n:
            out.update(median_insns=c[n // 2], p99_insns=c[min(n - 1, (n * 99) // 100)], max_insns=c[-1])
            out["max_ms_168mhz"] = c[-1] * CPI / (CLOCK_MHZ * 1e3)
            out["median_ms_168mhz"] = c[n // 2] * CPI / (CLOCK_MHZ * 1e3)
        return out


def image(real: str) -> Path:
    return BUILD / TARGET_PRESET[real] / "test" / "bench" / "m4" / "lcp_m4_bench.elf"


def host_twin(real: str, preset: str | None = None) -> Path:
    """The host build of the image: `preset`, or the optimised host preset of the real type."""
    return BUILD / (preset or HOST_PRESET[real]) / "test" / "bench" / "m4" / "lcp_m4_bench"


def plugin() -> Path:
    """The counting plugin of a host build (release or float, whichever was built)."""
    for preset in ("release", "float", "dev"):
        p = BUILD / preset / "test" / "bench" / "m4" / "libinsn_count_plugin.so"
        if p.exists():
            return p
    raise M4Error("the QEMU counting plugin is not built (cmake --build --preset release)")


def build(presets: list[str]) -> None:
    for preset in presets:
        for argv in (["cmake", "--preset", preset, "-Wno-dev"], ["cmake", "--build", "--preset", preset]):
            r = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True)
            if r.returncode:
                tail = "\n".join((r.stdout + r.stderr).strip().splitlines()[-15:])
                raise M4Error(f"{' '.join(argv)} failed:\n{tail}")


def _need(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        pkg = {"qemu-system-arm": "qemu-system-arm", "qemu-x86_64": "qemu-user", "valgrind": "valgrind",
               "arm-none-eabi-nm": "gcc-arm-none-eabi"}.get(tool, tool)
        raise M4Error(f"{tool} not found (Debian package {pkg}; tools/lcp installs it as root)")
    return path


def marker_args(exe: Path, emulated: bool) -> str:
    """series=0x..,begin=0x..,keep=0x..,skip=0x.. for the plugin, from the symbol table."""
    nm = _need("arm-none-eabi-nm" if emulated else "nm")
    r = subprocess.run([nm, str(exe)], capture_output=True, text=True)
    addr: dict[str, str] = {}
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[2].startswith("m4_mark_"):
            addr[parts[2][len("m4_mark_"):]] = parts[0]
    missing = {"series", "begin", "keep", "skip"} - addr.keys()
    if missing:
        raise M4Error(f"{exe}: marker functions missing from the symbol table: {sorted(missing)}")
    return ",".join(f"{k}=0x{addr[k]}" for k in ("series", "begin", "keep", "skip"))


def _argv(exe: Path, args: list[str], emulated: bool, plugin_arg: str | None) -> list[str]:
    if emulated:
        cmd = [_need(QEMU_ARM), "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
               "-semihosting-config", "enable=on,target=native", "-kernel", str(exe), "-append", " ".join(args)]
        return cmd + (["-plugin", plugin_arg] if plugin_arg else [])
    if plugin_arg:
        return [_need(QEMU_X86), "-plugin", plugin_arg, str(exe), *args]
    return [str(exe), *args]


def _execute(exe: Path, args: list[str], emulated: bool, count: bool, mode: str,
             timeout_s: float) -> tuple[str, list[str]]:
    """Run lcp_m4_bench; its stdout and (with count) the plugin's series lines."""
    if not exe.exists():
        raise M4Error(f"{exe} is not built")
    with tempfile.TemporaryDirectory() as tmp:
        counts_file = Path(tmp) / "counts.txt"
        plugin_arg = None
        if count:
            plugin_arg = f"{plugin()},{marker_args(exe, emulated)},out={counts_file}" + (",mode=insn" if mode == "insn" else "")
        argv = _argv(exe, args, emulated, plugin_arg)
        try:
            r = subprocess.run(argv, capture_output=True, text=True, timeout=timeout_s)
        except subprocess.TimeoutExpired as e:
            raise M4Error(f"{argv[0]} {exe.name} {' '.join(args)}: no end within {timeout_s:.0f} s") from e
        if r.returncode:
            raise M4Error(f"{exe.name} {' '.join(args)} exited with {r.returncode}: {(r.stderr or r.stdout).strip()[-500:]}")
        lines = counts_file.read_text().splitlines() if count else []
    return r.stdout, lines


def _series(exe: Path, stdout: str, lines: list[str], count: bool) -> list[Series]:
    infos = [json.loads(ln) for ln in stdout.splitlines() if ln.startswith("{")]
    series = []
    for i, info in enumerate(infos):
        counts: list[int] = []
        total = 0
        if count:
            if i >= len(lines):
                raise M4Error(f"{exe.name}: the plugin reported {len(lines)} series for {len(infos)} printed")
            f = lines[i].split()
            if f[0] != "series" or int(f[1]) != info["ticks"]:
                raise M4Error(f"{exe.name}: series {i}: plugin line '{lines[i][:60]}' does not match {info}")
            total = int(f[2])
            counts = [int(x) for x in f[3:]]
        series.append(Series(info, counts, total))
    return series


def run(exe: Path, args: list[str], *, emulated: bool = True, count: bool = True, mode: str = "tb",
        timeout_s: float = 1800.0) -> list[Series]:
    """Run lcp_m4_bench with these arguments; with count, under the plugin (mode tb or
    insn). Emulated: on qemu-system-arm; else the host twin (under qemu-x86_64 when
    counting). Returns one Series per series the program reported."""
    stdout, lines = _execute(exe, args, emulated, count, mode, timeout_s)
    return _series(exe, stdout, lines, count)


#: Columns of lcp_m4_bench --replay's per-tick lines (ints; the command bits and the hash hex).
REPLAY_COLUMNS = ("tick", "segment", "behaviour", "reason", "objects", "candidates", "feasible",
                  "accel_bits", "curvature_bits", "steer_bits", "hash")


def replay(recording: Path, real: str = "float", *, emulated: bool = True, count: bool = True,
           host_preset: str | None = None, timeout_s: float = 3600.0) -> tuple[list[dict[str, int]], Series]:
    """The planner on recorded inputs (lcp-ecu --record-inputs of the same real type), on
    the emulated M4F or on the host twin (natively, or under qemu-x86_64 when counting).
    Returns one dict per tick (REPLAY_COLUMNS) and the series (with count: instructions
    of every tick)."""
    exe = image(real) if emulated else host_twin(real, host_preset)
    stdout, lines = _execute(exe, ["--replay", str(recording)], emulated, count, "tb", timeout_s)
    series = _series(exe, stdout, lines, count)
    if len(series) != 1:
        raise M4Error(f"{exe.name} --replay {recording}: {len(series)} series reported")
    rows = []
    for ln in stdout.splitlines():
        f = ln.split()
        if len(f) != len(REPLAY_COLUMNS) or not f[0].isdigit():
            continue
        rows.append({c: int(v, 16) if c.endswith("bits") or c == "hash" else int(v) for c, v in zip(REPLAY_COLUMNS, f)})
    if len(rows) != series[0].info["ticks"] or (count and len(series[0].counts) != len(rows)):
        raise M4Error(f"{exe.name} --replay {recording}: {len(rows)} tick lines, {series[0].info['ticks']} ticks, "
                      f"{len(series[0].counts)} counts")
    return rows, series[0]


def measure(real: str, objects: tuple[int, ...] = (0, 8, 16, 32), ticks: int = 1000,
            seqs: tuple[str, ...] = SEQS, progress=None) -> list[dict[str, Any]]:
    """Instructions per tick on the emulated M4F for each sequence and object count."""
    rows = []
    for k, seq in enumerate(seqs):
        for s in run(image(real), ["--seq", seq, "--objects", ",".join(map(str, objects)), "--ticks", str(ticks)]):
            rows.append(s.figures())
        if progress is not None:
            progress(k + 1, len(seqs))
    return rows


def counting_check(seq: str = "adjust", objects: int = 32, ticks: int = 100, real: str = "double",
                   preset: str | None = None) -> dict[str, Any]:
    """The plugin's count of every planner tick (host twin under qemu-x86_64) against
    callgrind's instructions inside lcp_planner_tick on the same binary and arguments.
    Per instruction: on x86 under qemu-user a translation block can be left before its
    end, so the per-block count runs ~0.5 % high there; on the emulated M4F the two
    modes agree exactly (test_counting_per_block_equals_per_instruction)."""
    exe = host_twin(real, preset)
    args = ["--seq", seq, "--objects", str(objects), "--ticks", str(ticks)]
    s = run(exe, args, emulated=False, mode="insn")
    plugin_total = sum(x.total_insns for x in s)
    vg = _need("valgrind")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cg.out"
        r = subprocess.run([vg, "--tool=callgrind", f"--callgrind-out-file={out}", "--toggle-collect=lcp_planner_tick",
                            str(exe), *args], capture_output=True, text=True)
        if r.returncode or not out.exists():
            raise M4Error(f"callgrind failed: {r.stderr.strip()[-300:]}")
        cg = None
        for line in out.read_text().splitlines():
            if line.startswith("summary:") or line.startswith("totals:"):
                cg = int(line.split()[1])
    if not cg:
        raise M4Error("callgrind reported no instructions inside lcp_planner_tick")
    ticks_run = sum(x.info["total_ticks"] for x in s)
    return {"seq": seq, "objects": objects, "ticks": ticks_run, "plugin": plugin_total, "callgrind": cg,
            "rel_diff": (plugin_total - cg) / cg}


def trace(real: str, seq: str, n: int, emulated: bool, objects: int = 32,
          host_preset: str | None = None) -> list[tuple[int, int, int, float, float, float]]:
    """(segment, behaviour, reason, accel, curvature, steer) of the first n ticks, on the
    emulated M4F or on the host twin (of host_preset, default the real type's)."""
    exe = image(real) if emulated else host_twin(real, host_preset)
    if not exe.exists():
        raise M4Error(f"{exe} is not built")
    argv = _argv(exe, ["--seq", seq, "--objects", str(objects), "--trace", str(n)], emulated, None)
    r = subprocess.run(argv, capture_output=True, text=True, timeout=900)
    if r.returncode:
        raise M4Error(f"{exe.name} --trace exited with {r.returncode}: {r.stderr.strip()[-300:]}")
    rows = []
    for line in r.stdout.splitlines()[1:]:
        f = line.split()
        rows.append((int(f[1]), int(f[2]), int(f[3]), float(f[4]), float(f[5]), float(f[6])))
    if len(rows) != n:
        raise M4Error(f"{exe.name} --trace {n}: {len(rows)} rows")
    return rows


def lib_size(real: str) -> dict[str, int]:
    lib = BUILD / TARGET_PRESET[real] / "lib" / "liblcp.a"
    r = subprocess.run([_need("arm-none-eabi-size"), "-t", str(lib)], capture_output=True, text=True)
    if r.returncode:
        raise M4Error(f"arm-none-eabi-size {lib}: {r.stderr.strip()}")
    last = r.stdout.strip().splitlines()[-1].split()
    return {"text": int(last[0]), "data": int(last[1]), "bss": int(last[2])}


def footprint_image(real: str) -> Path:
    return BUILD / TARGET_PRESET[real] / "test" / "bench" / "m4" / "lcp_m4_footprint.elf"


# An input section line of a GNU ld map: " .text.name  0xADDR  0xSIZE  archive(member)",
# the name on its own line when it is long.
_MAP_SECTION = re.compile(r"^ (\.(?:text|rodata)\S*)(?:\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+))?\s*$")
_MAP_FILL = re.compile(r"^ \*fill\*\s+0x[0-9a-f]+\s+0x([0-9a-f]+)")
_MAP_CONT = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)\s*$")


def map_text_by_archive(map_text: str) -> dict[str, int]:
    """Bytes of .text and .rodata input sections the linker kept, by archive (or object
    file) name, and the alignment fill between them ("alignment"), from a GNU ld map
    (after "Linker script and memory map"; sections the linker discarded are listed
    before that line)."""
    out: dict[str, int] = {}
    lines = map_text.split("\n")
    try:
        i = lines.index("Linker script and memory map") + 1
    except ValueError:
        raise M4Error("link map without a memory map section") from None
    in_code = False
    while i < len(lines):
        if lines[i].startswith("."):  # an output section: .text and .rodata are flash code and constants
            in_code = lines[i].split()[0] in (".text", ".rodata")
        if in_code and (f := _MAP_FILL.match(lines[i])):
            out["alignment"] = out.get("alignment", 0) + int(f.group(1), 16)
        m = _MAP_SECTION.match(lines[i])
        size, origin = None, None
        if m and m.group(3):
            size, origin = int(m.group(3), 16), m.group(4)
        elif m and i + 1 < len(lines) and (c := _MAP_CONT.match(lines[i + 1])):
            size, origin = int(c.group(2), 16), c.group(3)
            i += 1
        if size and origin:
            name = Path(origin.split("(")[0]).name
            out[name] = out.get(name, 0) + size
        i += 1
    return out


def footprint(real: str) -> dict[str, Any]:
    """The planner's flash as linked (footprint.c: the public API only, --gc-sections):
    the image's sizes, the kept code by archive, and the soft-float double routines the
    image contains (a float build should contain none)."""
    elf = footprint_image(real)
    if not elf.exists():
        raise M4Error(f"{elf} is missing: build the {TARGET_PRESET[real]} preset")
    r = subprocess.run([_need("arm-none-eabi-size"), str(elf)], capture_output=True, text=True)
    if r.returncode:
        raise M4Error(f"arm-none-eabi-size {elf}: {r.stderr.strip()}")
    text, data, bss = (int(x) for x in r.stdout.strip().splitlines()[-1].split()[:3])
    by_archive = map_text_by_archive(elf.with_suffix(".map").read_text())
    nm = subprocess.run([_need("arm-none-eabi-nm"), str(elf)], capture_output=True, text=True)
    if nm.returncode:
        raise M4Error(f"arm-none-eabi-nm {elf}: {nm.stderr.strip()}")
    symbols = {f[-1] for f in (line.split() for line in nm.stdout.splitlines()) if f}
    soft_double = sorted(s for s in symbols if re.fullmatch(r"__aeabi_(d\w+|[lu]*l2d|f2d|i2d|ui2d)", s))
    return {"text": text, "data": data, "bss": bss, "by_archive": by_archive, "soft_double": soft_double,
            "symbols": len(symbols)}


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The budget figures of issue 12 from measure()'s rows of one real type, 32 objects."""
    r32 = [r for r in rows if r["objects"] == 32 and r.get("max_insns") is not None]
    idle = [r for r in r32 if r["seq"] == "idle"]
    return {
        "worst_insns": max(r["max_insns"] for r in r32),
        "worst_seq": max(r32, key=lambda r: r["max_insns"])["seq"],
        "idle_median_insns": idle[0]["median_insns"] if idle else None,
        "stack_bytes": max(r["stack_bytes"] for r in rows),
    }


def table(by_real: dict[str, list[dict[str, Any]]]) -> str:
    """Side-by-side table of instructions per tick, float vs double."""
    L = [f"{'sequence':<8} {'obj':>3} " + " ".join(
        f"{real + ' median':>13} {real + ' p99':>11} {real + ' max':>11} {'ms@168':>7}" for real in by_real)]
    keyed = {real: {(r["seq"], r["objects"]): r for r in rows} for real, rows in by_real.items()}
    first = next(iter(by_real.values()))
    for r0 in first:
        key = (r0["seq"], r0["objects"])
        cells = []
        for real in by_real:
            r = keyed[real].get(key)
            if r is None or r.get("median_insns") is None:
                cells.append(f"{'-':>13} {'-':>11} {'-':>11} {'-':>7}")
            else:
                cells.append(f"{r['median_insns'] / 1e6:>12.3f}M {r['p99_insns'] / 1e6:>10.3f}M "
                             f"{r['max_insns'] / 1e6:>10.3f}M {r['max_ms_168mhz']:>7.2f}")
        L.append(f"{key[0]:<8} {key[1]:>3} " + " ".join(cells))
    return "\n".join(L)


# SPDX-License-Identifier: Apache-2.0
"""The public structs have one layout: sizeof and offsetof of every field of every public
struct (lib/include/lcp/*.h) are the same with and without -fshort-enums on the host and
for the Cortex-M4F (arm-none-eabi-gcc, hard float), for each lcp_real_t. The host figures
come from a probe compiled and run here; the M4F build compiles _Static_asserts of the
host figures (it cannot run)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from lcptools.paths import ROOT

INCLUDE = ROOT / "lib" / "include"
HEADERS = ("lcp_types.h", "lcp_config.h", "lcp_planner.h")
M4F = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]


def public_fields() -> list[tuple[str, str]]:
    """(struct, field) for every field of every `typedef struct {...} name;` in the public
    headers (nested arrays and several declarators per line included)."""
    out: list[tuple[str, str]] = []
    for h in HEADERS:
        text = (INCLUDE / "lcp" / h).read_text()
        text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
        text = re.sub(r"//[^\n]*", "", text)
        for body, name in re.findall(r"typedef struct\s*\{(.*?)\}\s*(\w+)\s*;", text, flags=re.S):
            for decl in body.split(";"):
                decl = " ".join(decl.split())
                if not decl:
                    continue
                m = re.match(r"^(?:const\s+)?\w+\s+(.*)$", decl)
                assert m, (name, decl)
                for d in m.group(1).split(","):
                    field = re.sub(r"\[.*$", "", d.strip().lstrip("*")).strip()
                    out.append((name, field))
    return out


def _probe_source(fields: list[tuple[str, str]]) -> str:
    lines = ["#include <stdio.h>", "#include <stddef.h>", '#include "lcp/lcp.h"', "int main(void) {"]
    for s in sorted({s for s, _ in fields}):
        lines.append(f'    printf("{s} sizeof %zu\\n", sizeof({s}));')
    for s, f in fields:
        lines.append(f'    printf("{s}.{f} %zu %zu\\n", offsetof({s}, {f}), sizeof((({s} *)0)->{f}));')
    lines += ["    return 0;", "}"]
    return "\n".join(lines) + "\n"


def _host_layout(tmp: Path, real_float: int, short_enums: bool) -> str:
    src = tmp / "probe.c"
    src.write_text(_probe_source(public_fields()))
    exe = tmp / f"probe_{real_float}_{int(short_enums)}"
    cmd = ["gcc", "-std=c11", "-Wall", "-Wextra", "-Wpedantic", "-Werror", f"-DLCP_REAL_FLOAT={real_float}",
           f"-I{INCLUDE}", str(src), "-o", str(exe)] + (["-fshort-enums"] if short_enums else [])
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout


def test_public_fields_are_found() -> None:
    f = public_fields()
    assert ("lcp_inputs_t", "objects") in f and ("lcp_outputs_t", "preview") in f
    assert ("lcp_config_t", "weights") in f and ("lcp_counters_t", "envelope") in f
    assert ("lcp_preview_point_t", "v_mps") in f  # several declarators on one line


@pytest.mark.parametrize("real_float", [0, 1], ids=["double", "float"])
def test_layout_independent_of_short_enums(tmp_path: Path, real_float: int) -> None:
    a = _host_layout(tmp_path, real_float, False)
    b = _host_layout(tmp_path, real_float, True)
    assert a == b
    # an enum stored as a byte: the field the issue measured is one byte
    assert "lcp_outputs_t.segment" in a and re.search(r"^lcp_outputs_t\.segment \d+ 1$", a, flags=re.M)


@pytest.mark.parametrize("real_float", [1, 0], ids=["float", "double"])
def test_layout_matches_cortex_m4f(tmp_path: Path, real_float: int) -> None:
    gcc = shutil.which("arm-none-eabi-gcc")
    assert gcc, "arm-none-eabi-gcc is not installed (tools/apt-packages.txt: gcc-arm-none-eabi)"
    host = _host_layout(tmp_path, real_float, False)
    lines = ["#include <stddef.h>", '#include "lcp/lcp.h"']
    for k, ln in enumerate(host.splitlines()):
        parts = ln.split()
        if parts[1] == "sizeof":
            lines.append(f'_Static_assert(sizeof({parts[0]}) == {parts[2]}u, "{parts[0]} size");')
        else:
            s, f = parts[0].split(".", 1)
            lines.append(f'_Static_assert(offsetof({s}, {f}) == {parts[1]}u, "{parts[0]} offset");')
            lines.append(f'_Static_assert(sizeof((({s} *)0)->{f}) == {parts[2]}u, "{parts[0]} size");')
    src = tmp_path / "m4f_layout.c"
    src.write_text("\n".join(lines) + "\n")
    r = subprocess.run([gcc, *M4F, "-std=c11", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fsyntax-only",
                        f"-DLCP_REAL_FLOAT={real_float}", f"-I{INCLUDE}", str(src)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[:2000]

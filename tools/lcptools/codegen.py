# SPDX-License-Identifier: Apache-2.0
"""Build-time generator of DBC-derived C tables (run by CMake, not by hand).

Writes, from dbc/lcp.dbc:
  lcp_dbc_meta.h  physical MIN/MAX per signal (for clamp-before-encode), the E2E data
                  id of each protected message, the SecOC data id of each authenticator,
                  the object slots (count, first ids),
                  the pattern frame layout, the VAL_ choices of LCP_STATUS, and
                  compile-time checks that the planner (lcp_types.h, lcp_limits.h)
                  agrees with all of it;
  codec_probe.c   a test program that decodes (and encodes) every message with the
                  generated cantools C codec, for the differential test against the
                  Python cantools decoder (test/py/test_codec_diff.py).
The cantools C codec itself (lcp_dbc.c/.h) comes from `cantools generate_c_source`.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from typing import cast

import cantools


def c_name(name: str) -> str:
    """cantools' snake_case of a DBC name (same rule as its C generator)."""
    s = re.sub(r"(.)([A-Z][a-z]+)", r"\1_\2", name)
    s = re.sub(r"(_+)", "_", s)
    return re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", s).lower()


#: LCP_STATUS signals with a VAL_ table and the planner enum prefix they carry.
STATUS_ENUMS = {"Behaviour": ("LCP_BEH_", "LCP_BEH_COUNT_"), "Segment": ("LCP_SEG_", "LCP_SEG_COUNT_"),
                "Side": ("LCP_SIDE_", "LCP_SIDE_COUNT_"), "Category": ("LCP_CAT_", "LCP_CAT_COUNT_"),
                "Gap": ("LCP_GAP_", "LCP_GAP_COUNT_"), "Reason": ("LCP_REASON_", "LCP_REASON_COUNT_"),
                "InputError": ("LCP_", "LCP_ERR_COUNT_"), "LimitingRule": ("LCP_RULE_", "LCP_RULE_COUNT_"),
                "CheckRule": ("LCP_VETO_", "LCP_VETO_COUNT_")}


def object_slots(db: cantools.database.can.Database, where: str) -> tuple[int, int, int]:
    """(slot count, first OBJ_A id, first OBJ_B id); the slot ids must be contiguous."""
    slots: dict[str, list[int]] = {"A": [], "B": []}
    for m in db.messages:
        mm = re.fullmatch(r"OBJ_([AB])_(\d+)", m.name)
        if mm:
            slots[mm.group(1)].append(m.frame_id)
    a, b = sorted(slots["A"]), sorted(slots["B"])
    if not a or len(a) != len(b) or a != list(range(a[0], a[0] + len(a))) or b != list(range(b[0], b[0] + len(b))):
        raise SystemExit(f"{where}: OBJ_A_nn / OBJ_B_nn must be two equal runs of contiguous frame ids")
    return len(a), a[0], b[0]


def facts(db: cantools.database.can.Database, where: str) -> list[str]:
    """Facts the firmware takes from the bus description, and checks against lib/."""
    n, a0, b0 = object_slots(db, where)
    pat = db.get_message_by_name("LCP_PATTERN")
    rows_attr = pat.dbc.attributes.get("LcpPatternRows") if pat.dbc else None
    if rows_attr is None or not rows_attr.value:
        raise SystemExit(f"{where}: LCP_PATTERN needs the LcpPatternRows attribute")
    group = pat.get_signal_by_name("Group")
    per_frame = sum(1 for sg in pat.signals if re.fullmatch(r"Row\d+", sg.name))
    groups = int(group.maximum or 0) + 1
    if groups * per_frame < int(rows_attr.value):
        raise SystemExit(f"{where}: LCP_PATTERN carries {groups} x {per_frame} rows < LcpPatternRows")
    out = ["", "/* Object slots: one id per slot for the A and B halves (contiguous). */",
           f"#define LCP_DBC_OBJ_SLOTS ({n}u)", f"#define LCP_DBC_OBJ_A_FIRST_ID ({a0:#x}u)",
           f"#define LCP_DBC_OBJ_B_FIRST_ID ({b0:#x}u)",
           "/* LCP_PATTERN: rows of the pattern column, frames (groups) per cycle, rows per frame. */",
           f"#define LCP_DBC_LCP_PATTERN_ROWS ({int(rows_attr.value)}u)", f"#define LCP_DBC_LCP_PATTERN_GROUPS ({groups}u)",
           f"#define LCP_DBC_LCP_PATTERN_ROWS_PER_FRAME ({per_frame}u)"]
    st = db.get_message_by_name("LCP_STATUS")
    checks = ["", "/* The planner and the bus agree (compile-time; include after lcp/lcp.h). */",
              "#define LCP_DBC_CHECK_PLANNER() \\",
              "    _Static_assert(LCP_DBC_LCP_PATTERN_ROWS == LCP_PATTERN_ROWS, \"LcpPatternRows != LCP_PATTERN_ROWS\"); \\"]
    for sig, (prefix, count) in STATUS_ENUMS.items():
        sg = st.get_signal_by_name(sig)
        if not sg.choices:
            raise SystemExit(f"{where}: LCP_STATUS.{sig} needs a VAL_ table")
        su = c_name(sig).upper()
        for v, name in sg.choices.items():
            cname = f"{prefix}{'ERR_' if sig == 'InputError' and str(name) != 'OK' else ''}{name}"
            out.append(f"#define LCP_DBC_LCP_STATUS_{su}_{name} ({int(v)})")
            checks.append(f"    _Static_assert({cname} == {int(v)}, \"DBC LCP_STATUS.{sig} {name} != {cname}\"); \\")
        checks.append(f"    _Static_assert({count} == {len(sg.choices)}, \"DBC LCP_STATUS.{sig} has not every value of {count}\"); \\")
        if sorted(int(v) for v in sg.choices) != list(range(len(sg.choices))):
            raise SystemExit(f"{where}: LCP_STATUS.{sig} choices must be 0..n-1")
        names = ", ".join(f'"{sg.choices[v]}"' for v in sorted(sg.choices))
        out.append(f"#define LCP_DBC_LCP_STATUS_{su}_NAMES {{{names}}}")
    checks.append("    _Static_assert(1, \"\")")
    return out + checks


def generate(dbc_path: str, out_dir: str) -> None:
    db = cast(cantools.database.can.Database, cantools.database.load_file(dbc_path, strict=True))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta = [
        "/* Generated from dbc/lcp.dbc by tools/lcptools/codegen.py at build time. Do not edit. */",
        "#ifndef LCP_DBC_META_H", "#define LCP_DBC_META_H", "",
    ]
    for m in db.messages:
        mu = c_name(m.name).upper()
        did = m.dbc.attributes.get("LcpE2EDataId") if m.dbc else None
        if did is not None and did.value:
            meta.append(f"#define LCP_DBC_{mu}_E2E_DATA_ID ({did.value}u)")
        sid = m.dbc.attributes.get("LcpSecOCDataId") if m.dbc else None
        if sid is not None and sid.value:
            meta.append(f"#define LCP_DBC_{mu}_SECOC_DATA_ID ({sid.value}u)")
        for s in m.signals:
            su = c_name(s.name).upper()
            if s.minimum is None or s.maximum is None:
                raise SystemExit(f"{dbc_path}: {m.name}.{s.name} has no [min|max] range")
            meta.append(f"#define LCP_DBC_{mu}_{su}_MIN ({float(s.minimum)!r})")
            meta.append(f"#define LCP_DBC_{mu}_{su}_MAX ({float(s.maximum)!r})")
            meta.append(f"#define LCP_DBC_{mu}_{su}_SCALE ({float(s.scale)!r})")
    meta += facts(db, dbc_path)
    meta += ["", "#endif", ""]
    (out / "lcp_dbc_meta.h").write_text("\n".join(meta))

    probe = [
        "/* Generated by tools/lcptools/codegen.py: decode/encode every message with the",
        " * generated C codec. stdin lines: 'D <id hex> <16 hex digits>' -> decoded values,",
        " * 'E <id hex> v1 v2 ...' (physical, in DBC signal order) -> packed payload. */",
        "#include <stdio.h>", "#include <stdlib.h>", "#include <string.h>", "#include <inttypes.h>",
        '#include "lcp_dbc.h"', '#include "lcp_dbc_meta.h"', "",
        "/* Same rule as firmware_sim/tx.c: NaN and values below the range map to its minimum. */",
        "static double clampd(double x, double lo, double hi) { return !(x >= lo) ? lo : (x > hi ? hi : x); }", "",
        "static int decode(unsigned id, const uint8_t *d) {", "    switch (id) {",
    ]
    for m in db.messages:
        n = c_name(m.name)
        probe.append(f"    case {m.frame_id}u: {{ struct lcp_dbc_{n}_t x; if (lcp_dbc_{n}_unpack(&x, d, 8)) return 1;")
        probe.append(f'        printf("{m.frame_id:x}");')
        for s in m.signals:
            sn = c_name(s.name)
            probe.append(f'        printf(" %.17g", lcp_dbc_{n}_{sn}_decode(x.{sn}));')
        probe.append('        printf("\\n"); return 0; }')
    probe += ["    default: return 2;", "    }", "}", "",
              "static int encode(unsigned id, const double *v, unsigned nv) {", "    uint8_t d[8] = {0};",
              "    switch (id) {"]
    for m in db.messages:
        n = c_name(m.name)
        mu = n.upper()
        probe.append(f"    case {m.frame_id}u: {{ struct lcp_dbc_{n}_t x; if (nv != {len(m.signals)}u) return 3; lcp_dbc_{n}_init(&x);")
        for i, s in enumerate(m.signals):
            sn = c_name(s.name)
            su = sn.upper()
            probe.append(f"        x.{sn} = lcp_dbc_{n}_{sn}_encode(clampd(v[{i}], LCP_DBC_{mu}_{su}_MIN, LCP_DBC_{mu}_{su}_MAX));")
        probe.append(f"        if (lcp_dbc_{n}_pack(d, &x, 8) != 8) {{ return 1; }}")
        probe.append("        break; }")
    probe += ["    default: return 2;", "    }",
              '    for (unsigned i = 0; i < 8; ++i) printf("%02x", d[i]);', '    printf("\\n");', "    return 0;", "}", "",
              "int main(void) {", "    char line[1024];", "    while (fgets(line, sizeof line, stdin)) {",
              "        unsigned id; char *p = line + 2;", "        if (line[0] == 'D') {",
              "            char hex[17] = {0}; uint8_t d[8];",
              '            if (sscanf(p, "%x %16s", &id, hex) != 2) return 4;',
              '            for (unsigned i = 0; i < 8; ++i) { unsigned b; sscanf(hex + 2 * i, "%2x", &b); d[i] = (uint8_t)b; }',
              '            if (decode(id, d)) { printf("error\\n"); }',
              "        } else if (line[0] == 'E') {",
              "            double v[16]; unsigned nv = 0; char *end;", "            id = (unsigned)strtoul(p, &end, 16);",
              "            p = end;", "            while (nv < 16) { double x = strtod(p, &end); if (end == p) break; v[nv++] = x; p = end; }",
              '            if (encode(id, v, nv)) { printf("error\\n"); }', "        }", "        fflush(stdout);",
              "    }", "    return 0;", "}", ""]
    (out / "codec_probe.c").write_text("\n".join(probe))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print("usage: codegen.py DBC OUT_DIR", file=sys.stderr)
        raise SystemExit(2)
    generate(sys.argv[1], sys.argv[2])

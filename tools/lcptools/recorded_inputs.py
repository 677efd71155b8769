# SPDX-License-Identifier: Apache-2.0
"""Recorded planner inputs (`lcp-ecu --record-inputs FILE`, docs/recorded-inputs.md).

A recording is a 32-byte header, the lcp_config_t in effect and one record per planner
tick: the tick time (u64 microseconds) and the lcp_inputs_t as it is in memory. The
struct layout is fixed by the C header's _Static_asserts for a given lcp_real_t and
LCP_MAX_OBJECTS; here it is derived from one field table (FIELDS, in C declaration
order) with C's natural-alignment rules, and test/py/test_recorded_inputs.py checks
every offset against the C compiler's offsetof.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

MAGIC = b"LCPINREC"
VERSION = 1
HEADER = np.dtype([("magic", "S8"), ("version", "<u4"), ("header_bytes", "<u4"), ("real_bytes", "<u4"),
                   ("max_objects", "<u4"), ("config_bytes", "<u4"), ("inputs_bytes", "<u4")])
assert HEADER.itemsize == 32

#: The public input structs of lib/include/lcp/lcp_types.h, fields in declaration order.
#: A type is "real" (lcp_real_t), a numpy scalar code, or the name of another struct;
#: an optional third item is an array length ("N" = LCP_MAX_OBJECTS).
FIELDS: dict[str, list[tuple[Any, ...]]] = {
    "lcp_host_t": [("speed_mps", "real"), ("accel_mps2", "real"), ("yaw_rate_radps", "real"),
                   ("steer_angle_rad", "real"), ("lat_offset_m", "real"), ("heading_err_rad", "real"),
                   ("lane_width_m", "real"), ("curvature_1pm", "real"), ("lane_index", "u1"),
                   ("lane_count", "u1")],
    "lcp_request_t": [("direction", "u1"), ("has_end", "u1"), ("dist_to_end_m", "real"),
                      ("time_to_end_s", "real"), ("mandatory", "u1"), ("lane_ends", "u1")],
    "lcp_object_t": [("id", "<u2"), ("rel_s_m", "real"), ("rel_d_m", "real"), ("rel_vs_mps", "real"),
                     ("rel_vd_mps", "real"), ("accel_mps2", "real"), ("length_m", "real"), ("width_m", "real"),
                     ("heading_rad", "real"), ("behaviour", "u1")],
    "lcp_inputs_t": [("host", "lcp_host_t"), ("request", "lcp_request_t"), ("object_count", "u1"),
                     ("objects", "lcp_object_t", "N"), ("valid", "u1")],
}


def struct_dtype(name: str, real_bytes: int, max_objects: int) -> np.dtype:
    """The numpy dtype of a public struct (offsets and padding as the C compiler lays it out)."""
    names, formats, offsets = [], [], []
    off = 0
    align = 1
    for f in FIELDS[name]:
        fname, ftype = f[0], f[1]
        dt: np.dtype[Any]
        if ftype == "real":
            dt = np.dtype("<f4" if real_bytes == 4 else "<f8")
        elif ftype in FIELDS:
            dt = struct_dtype(ftype, real_bytes, max_objects)
        else:
            dt = np.dtype(ftype)
        a = dt.alignment if dt.fields is None else _alignment(ftype, real_bytes)
        if len(f) > 2:
            dt = np.dtype((dt, (max_objects if f[2] == "N" else int(f[2]),)))
        off = (off + a - 1) // a * a
        names.append(fname)
        formats.append(dt)
        offsets.append(off)
        off += dt.itemsize
        align = max(align, a)
    size = (off + align - 1) // align * align
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": size})


def _alignment(name: str, real_bytes: int) -> int:
    a = 1
    for f in FIELDS[name]:
        t = f[1]
        a = max(a, real_bytes if t == "real" else _alignment(t, real_bytes) if t in FIELDS else np.dtype(t).alignment)
    return a


def record_dtype(real_bytes: int, max_objects: int) -> np.dtype:
    """One record: the tick time and the inputs (packed: the inputs follow the u64 directly)."""
    inputs = struct_dtype("lcp_inputs_t", real_bytes, max_objects)
    return np.dtype({"names": ["now_us", "inputs"], "formats": ["<u8", inputs], "offsets": [0, 8],
                     "itemsize": 8 + inputs.itemsize})


class RecordingError(ValueError):
    """Not a recording, or one of another layout; the message says which."""


@dataclass
class Recording:
    header: dict[str, int]
    config: bytes  # the lcp_config_t in effect, as in memory
    records: np.ndarray  # record_dtype: records["now_us"], records["inputs"]["host"]["speed_mps"], ...

    @property
    def ticks(self) -> int:
        return len(self.records)

    @property
    def config_tick_s(self) -> float:
        """lcp_config_t.tick_s (its first field)."""
        return float(np.frombuffer(self.config[: self.header["real_bytes"]],
                                   "<f4" if self.header["real_bytes"] == 4 else "<f8")[0])


def read(path: str | Path) -> Recording:
    """Read a recording; RecordingError when the file is not one or is cut inside a record."""
    data = Path(path).read_bytes()
    if len(data) < HEADER.itemsize or data[:8] != MAGIC:
        raise RecordingError(f"{path}: not a recording of planner inputs (no LCPINREC magic)")
    h = np.frombuffer(data[: HEADER.itemsize], HEADER)[0]
    header = {k: int(h[k]) for k in HEADER.names or () if k != "magic"}
    if header["version"] != VERSION or header["header_bytes"] != HEADER.itemsize:
        raise RecordingError(f"{path}: recording version {header['version']}, this reader reads {VERSION}")
    if header["real_bytes"] not in (4, 8):
        raise RecordingError(f"{path}: real_bytes {header['real_bytes']} (4 or 8 expected)")
    rec = record_dtype(header["real_bytes"], header["max_objects"])
    if rec.itemsize != 8 + header["inputs_bytes"]:
        raise RecordingError(f"{path}: lcp_inputs_t of {header['inputs_bytes']} bytes, the layout gives "
                             f"{rec.itemsize - 8}")
    body = data[HEADER.itemsize + header["config_bytes"]:]
    if len(data) < HEADER.itemsize + header["config_bytes"] or len(body) % rec.itemsize:
        raise RecordingError(f"{path}: cut inside a record ({len(body)} bytes of {rec.itemsize}-byte records)")
    config = data[HEADER.itemsize: HEADER.itemsize + header["config_bytes"]]
    return Recording(header, config, np.frombuffer(body, rec))

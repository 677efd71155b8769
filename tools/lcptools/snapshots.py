# SPDX-License-Identifier: Apache-2.0
"""The moments of a lane change as pictures: the vehicles as boxes at the request, the
start of the lateral motion, the crossing of the lane line and the end of the run, in
the host's frame (s - s_host, d), with the lanes, the ids and a legend. Used by the
plots of `lcp run` and `lcp sumo` (rows of loop.Run or of the SUMO bridge)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

#: LCP_STATUS.Segment of the lateral motion (the DBC's value table).
SEG_MOTION = 2
#: Without lcp's segment (SUMO's driver), the motion starts when the host is this far sideways [m].
START_OFFSET_M = 0.2
MOMENT_COLORS = {"request": "#4c78a8", "start": "#f58518", "crossing": "#54a24b", "end": "#7f7f7f"}


def moments(rows: list[dict[str, Any]]) -> list[tuple[str, int]]:
    """(name, row index) of request, start, crossing and end; those that did not happen are left out."""
    if not rows:
        return []
    out: list[tuple[str, int]] = []
    req = next((i for i, r in enumerate(rows) if r.get("request")), None)
    if req is not None:
        out.append(("request", req))
    if rows[0].get("segment", -1) >= 0:
        start = next((i for i, r in enumerate(rows) if r.get("segment") == SEG_MOTION), None)
    else:
        d0 = rows[0]["host_d"]
        start = next((i for i, r in enumerate(rows) if i >= (req or 0) and abs(r["host_d"] - d0) > START_OFFSET_M),
                     None)
    if start is not None:
        out.append(("start", start))
    lane0 = rows[0]["lane"]
    cross = next((i for i, r in enumerate(rows) if r["lane"] != lane0), None)
    if cross is not None:
        out.append(("crossing", cross))
    out.append(("end", len(rows) - 1))
    return out


def _size(n: Any, sizes: dict[str, tuple[float, float]]) -> tuple[float, float]:
    if len(n) >= 7:
        return float(n[5]), float(n[6])
    return sizes.get(str(n[0]), (4.5, 1.8))


def mark_moments(ax: Any, rows: list[dict[str, Any]], host_size: tuple[float, float]) -> None:
    """The host's box at each moment on a road-frame (s, d) axis, with a legend entry each."""
    ln, wd = host_size
    handles = []
    for name, i in moments(rows):
        r = rows[i]
        c = MOMENT_COLORS[name]
        ax.add_patch(Rectangle((r["host_s"] - ln / 2, r["host_d"] - wd / 2), ln, wd, facecolor=c, edgecolor="k",
                               lw=0.6, zorder=5))
        handles.append(Line2D([], [], marker="s", ls="", color=c, markeredgecolor="k",
                              label=f"host at {name} (t={r['t']:.1f} s)"))
    if handles:
        ax.legend(handles=handles + ax.get_legend_handles_labels()[0], fontsize=7, loc="upper left", ncol=2)


def plot_moments(rows: list[dict[str, Any]], path: Path, title: str, lanes: tuple[int, int], lane_width_m: float,
                 host_size: tuple[float, float], sizes: dict[str, tuple[float, float]] | None = None,
                 range_m: float = 80.0) -> Path:
    """One panel per moment: every vehicle within range_m as a box around the host."""
    ms = moments(rows)
    sizes = sizes or {}
    w = lane_width_m
    fig, axs = plt.subplots(len(ms), 1, figsize=(11, 1.9 * len(ms) + 0.8), squeeze=False, sharex=True)
    for ax, (name, i) in zip(axs[:, 0], ms):
        r = rows[i]
        for k in range(lanes[0], lanes[1] + 2):
            edge = k in (lanes[0], lanes[1] + 1)
            ax.axhline((k - 0.5) * w, color="0.5", lw=1.2 if edge else 0.8, ls="-" if edge else "--")
        for n in r["neighbours"]:
            rel = n[1] - r["host_s"]
            if abs(rel) > range_m + 10:
                continue
            ln, wd = _size(n, sizes)
            ax.add_patch(Rectangle((rel - ln / 2, n[2] - wd / 2), ln, wd, facecolor="#9ecae9", edgecolor="#1f4e79",
                                   lw=0.8))
            if abs(rel) <= range_m:
                ax.annotate(f"#{n[0]}", (rel, n[2] + wd / 2 + 0.15), fontsize=6, ha="center")
            ax.annotate(f"{n[3]:.0f}", (rel, n[2] - 0.35), fontsize=5, ha="center", va="center", color="#1f4e79")
        ln, wd = host_size
        ax.add_patch(Rectangle((-ln / 2, r["host_d"] - wd / 2), ln, wd, facecolor=MOMENT_COLORS[name],
                               edgecolor="k", lw=1.0))
        ax.annotate(f"host {r['host_v']:.0f} m/s", (0, r["host_d"] + wd / 2 + 0.15), fontsize=6, ha="center")
        ax.set_xlim(-range_m, range_m)
        ax.set_ylim((lanes[0] - 0.6) * w, (lanes[1] + 0.6) * w)
        ax.set_ylabel("d [m]", fontsize=8)
        ax.set_title(f"{name} at t = {r['t']:.2f} s", fontsize=9, loc="left")
    axs[-1, 0].set_xlabel("s - s_host [m]")
    handles = [Rectangle((0, 0), 1, 1, facecolor=c, edgecolor="k", label=f"host at {n}")
               for n, c in MOMENT_COLORS.items() if n in {m for m, _ in ms}]
    handles.append(Rectangle((0, 0), 1, 1, facecolor="#9ecae9", edgecolor="#1f4e79",
                             label="other vehicles (#id, speed in m/s)"))
    top = 1.0 - 0.75 / (1.9 * len(ms) + 0.8)
    fig.suptitle(title, fontsize=10, x=0.01, y=0.995, ha="left")
    fig.legend(handles=handles, loc="upper right", bbox_to_anchor=(0.995, top + 0.35 / (1.9 * len(ms) + 0.8)),
               fontsize=7, ncol=len(handles))
    fig.tight_layout(rect=(0, 0, 1, top))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path

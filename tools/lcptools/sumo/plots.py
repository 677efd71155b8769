# SPDX-License-Identifier: Apache-2.0
"""Plots of one co-simulation episode (matplotlib, PNG): top-down view with SUMO's
vehicles, time series of the host, and lcp's segment/behaviour timeline."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lcptools.evaluate import BEH_NAMES, SEG_NAMES  # noqa: E402
from lcptools.snapshots import mark_moments, plot_moments  # noqa: E402
from lcptools.sumo.bridge import Episode  # noqa: E402


def plot_episode(ep: Episode, out_dir: Path, stem: str) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = ep.rows
    road = ep.world.road
    w = road.lane_width_m
    t = np.array([r["t"] for r in rows])
    files: list[Path] = []

    # 1. Top-down, relative to the host: every vehicle SUMO had within range, every 0.2 s.
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(12, 6.4))
    stride = 10
    for a_ in (ax, axr):
        for k in range(road.n_max + 1):
            a_.axhline((k - 0.5) * w, color="0.6", lw=1, ls="-" if k in (0, road.n_max) else "--")
        a_.set_ylim(-0.5 * w - 0.5, (road.n_max - 0.5) * w + 0.5)
        a_.set_ylabel("d [m]")
    for p in road.pieces:  # lanes that do not exist on a piece
        for g in range(road.n_max):
            if not p.lo <= g <= p.hi:
                ax.fill_between([p.s0_m, p.s1_m], (g - 0.5) * w, (g + 0.5) * w, color="0.85")
    if road.end_m is not None:
        ax.axvline(road.end_m, color="red", lw=1.5, label=road.end_kind)
        ax.legend(fontsize=7, loc="upper right")
    ns, nd, nt, rs = [], [], [], []
    for r in rows[::stride]:
        for n in r["neighbours"]:
            ns.append(n[1])
            nd.append(n[2])
            nt.append(r["t"])
            rs.append(n[1] - r["host_s"])
    ax.scatter(ns, nd, c=nt, cmap="Blues", s=3, vmin=0, vmax=t[-1])
    axr.scatter(rs, nd, c=nt, cmap="Blues", s=3, vmin=0, vmax=t[-1])
    hs_ = ax.scatter([r["host_s"] for r in rows[::stride]], [r["host_d"] for r in rows[::stride]], c=t[::stride],
                     cmap="Reds", s=8, vmin=0, vmax=t[-1])
    axr.scatter([0.0] * len(rows[::stride]), [r["host_d"] for r in rows[::stride]], c=t[::stride], cmap="Reds", s=8,
                vmin=0, vmax=t[-1])
    for c in ep.collisions:
        i = min(int(round(c["t"] / (t[1] - t[0]))) if len(t) > 1 else 0, len(rows) - 1)
        ax.plot(rows[i]["host_s"], rows[i]["host_d"], "kx", ms=10)
    fig.colorbar(hs_, ax=[ax, axr], label="t [s] (host red, SUMO vehicles blue)")
    s_h = [r["host_s"] for r in rows]
    ax.set_xlim(min(s_h) - 100, max(s_h) + 100)
    ax.set_xlabel("s [m]")
    axr.set_xlim(-120, 120)
    axr.set_xlabel("s - s_host [m]")
    ax.set_title(f"{stem}: top-down view (road frame, and relative to the host)")
    host_size = (ep.world.host.length_m, ep.world.host.width_m)
    mark_moments(ax, rows, host_size)
    files.append(out_dir / f"{stem}_topdown.png")
    fig.savefig(files[-1], dpi=100)
    plt.close(fig)
    lo = min(p.lo for p in road.pieces)
    files.append(plot_moments(rows, out_dir / f"{stem}_moments.png", f"{stem}: the vehicles at the request, the "
                              "start, the crossing and the end (host frame)", (lo, road.n_max - 1), w, host_size))

    # 2. Time series and lcp's timeline.
    lcp = rows and rows[0]["segment"] >= 0
    fig, axs = plt.subplots(5 if lcp else 3, 1, figsize=(11, 10 if lcp else 7), sharex=True)
    axs[0].plot(t, [r["host_v"] for r in rows], label="host speed")
    axs[0].set_ylabel("speed [m/s]")
    axs[1].plot(t, [r["host_a"] for r in rows], label="actual")
    if lcp:
        axs[1].plot(t, [r["cmd_accel"] for r in rows], label="TargetAccel", lw=0.8)
    axs[1].set_ylabel("accel [m/s²]")
    axs[1].legend(fontsize=7)
    axs[2].plot(t, [r["host_d"] for r in rows])
    axs[2].set_ylabel("d [m]")
    if lcp:
        axs[3].step(t, [r["segment"] for r in rows], where="post", color="tab:blue")
        axs[3].set_yticks(range(6))
        axs[3].set_yticklabels([SEG_NAMES[k] for k in range(6)], fontsize=7)
        axs[3].set_ylabel("segment")
        axs[4].step(t, [r["behaviour"] for r in rows], where="post", color="tab:orange")
        axs[4].set_yticks(range(5))
        axs[4].set_yticklabels([BEH_NAMES[k] for k in range(5)], fontsize=7)
        axs[4].set_ylabel("behaviour")
    axs[-1].set_xlabel("t [s]")
    axs[0].set_title(f"{stem}: time series" + (" and lcp's segment/behaviour timeline" if lcp else " (SUMO's driver)"))
    fig.tight_layout()
    files.append(out_dir / f"{stem}_series.png")
    fig.savefig(files[-1], dpi=100)
    plt.close(fig)
    return files

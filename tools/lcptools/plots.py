# SPDX-License-Identifier: Apache-2.0
"""Plots of one run (matplotlib, PNG): top-down view, time series, behaviour/segment
timeline, 9-cell grid over time, and the driving-scene pattern as a heat map in the
manner of the paper's Figs. 11 and 13."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lcptools.evaluate import BEH_NAMES, RULES, SEG_NAMES  # noqa: E402
from lcptools.loop import Run  # noqa: E402
from lcptools.snapshots import mark_moments, plot_moments  # noqa: E402

PATTERN_ROWS = (["bias"] + [f"{c} {f}" for c in ("own front", "own back", "tgt front", "tgt side", "tgt back")
                            for f in ("occ", "dist", "speed")]
                + ["curvature", "host speed", "host accel", "host lat speed", "host lat accel", "urgency dist",
                   "urgency time"]
                + [f"{c} lat" for c in ("own front", "own back", "tgt front", "tgt side", "tgt back")])
GRID_CELLS = ["LF", "F", "RF", "L", "R", "LB", "B", "RB"]


def plot_run(run: Run, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = run.rows
    sc = run.scenario
    t = np.array([r["t"] for r in rows])
    files = []

    # 1. Top-down views: on the road (s, d), and relative to the host (s - s_host, d),
    #    which shows the gaps opening and closing as in the paper's Fig. 12.
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(12, 6.4))
    w = sc.road.lane_width_m
    # Bodies parked outside their recorded time (CommonRoad) lie far off the road.
    s_all = [r["host_s"] for r in rows] + [n[1] for r in rows for n in r["neighbours"] if abs(n[1] - r["host_s"]) < 1e4]
    s_lo, s_hi = min(s_all), max(s_all)
    ids = [n.id for n in sc.neighbours]
    for a_ in (ax, axr):
        for k in range(sc.road.lanes + 1):
            a_.axhline((k - 0.5) * w, color="0.6", lw=1, ls="-" if k in (0, sc.road.lanes) else "--")
        a_.set_ylim(-0.5 * w - 0.5, (sc.road.lanes - 0.5) * w + 0.5)
        a_.set_ylabel("d [m]")
    if sc.road.end_m is not None:
        ax.axvline(sc.road.end_m, color="red", lw=1.5, label=sc.road.end_kind)
        ax.legend(fontsize=7, loc="upper right")
    for i, nid in enumerate(ids):
        s_ = [r["neighbours"][i][1] for r in rows]
        d_ = [r["neighbours"][i][2] for r in rows]
        ax.scatter(s_[::10], d_[::10], c=t[::10], cmap="Blues", s=6, vmin=0, vmax=t[-1])
        ax.annotate(f"#{nid}", (s_[0], d_[0]), fontsize=7)
        rel = [sn - r["host_s"] for sn, r in zip(s_, rows)]
        axr.scatter(rel[::10], d_[::10], c=t[::10], cmap="Blues", s=6, vmin=0, vmax=t[-1])
        axr.annotate(f"#{nid}", (rel[0], d_[0]), fontsize=7)
    sc_h = ax.scatter([r["host_s"] for r in rows][::10], [r["host_d"] for r in rows][::10], c=t[::10],
                      cmap="Reds", s=8, vmin=0, vmax=t[-1])
    axr.scatter([0.0] * len(rows[::10]), [r["host_d"] for r in rows][::10], c=t[::10], cmap="Reds", s=8,
                vmin=0, vmax=t[-1])
    fig.colorbar(sc_h, ax=[ax, axr], label="t [s] (host red, others blue)")
    ax.set_xlim(s_lo - 5, s_hi + 5)
    ax.set_xlabel("s [m]")
    axr.set_xlim(-100, 100)
    axr.set_xlabel("s - s_host [m]")
    ax.set_title(f"{sc.name}: top-down view (road frame, and relative to the host)")
    host_size = (sc.host.length_m, sc.host.width_m)
    mark_moments(ax, rows, host_size)
    files.append(out_dir / f"{sc.name}_topdown.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    files.append(plot_moments(rows, out_dir / f"{sc.name}_moments.png", f"{sc.name}: the vehicles at the request, "
                              "the start, the crossing and the end (host frame)", (0, sc.road.lanes - 1),
                              sc.road.lane_width_m, host_size, {str(n.id): (n.length_m, n.width_m)
                                                               for n in sc.neighbours}))

    # 2. Time series and timeline.
    fig, axs = plt.subplots(7, 1, figsize=(11, 14), sharex=True)
    axs[0].plot(t, [r["host_v"] for r in rows], label="host speed")
    for i, nid in enumerate(ids):
        axs[0].plot(t, [r["neighbours"][i][3] for r in rows], lw=0.8, ls="--", label=f"#{nid}")
    axs[0].set_ylabel("speed [m/s]")
    axs[0].legend(fontsize=7, ncol=6)
    axs[1].plot(t, [r["cmd_accel"] for r in rows], label="target")
    axs[1].plot(t, [r["host_a"] for r in rows], label="actual")
    axs[1].set_ylabel("accel [m/s²]")
    axs[1].legend(fontsize=7)
    axs[2].plot(t, [r["cmd_steer"] for r in rows], label="target steer")
    axs[2].plot(t, [r["host_steer"] for r in rows], label="steer")
    axs[2].set_ylabel("steer [rad]")
    axs[2].legend(fontsize=7)
    axs[3].plot(t, [r["host_d"] for r in rows])
    axs[3].set_ylabel("d [m]")
    axs[4].step(t, [r["segment"] for r in rows], where="post", color="tab:blue")
    axs[4].set_yticks(range(6))
    axs[4].set_yticklabels([SEG_NAMES[k] for k in range(6)], fontsize=7)
    axs[4].set_ylabel("segment")
    axs[5].step(t, [r["behaviour"] for r in rows], where="post", color="tab:orange")
    axs[5].set_yticks(range(5))
    axs[5].set_yticklabels([BEH_NAMES[k] for k in range(5)], fontsize=7)
    axs[5].set_ylabel("behaviour")
    # The rule that bound the acceleration command each tick (LCP_STATUS.LimitingRule),
    # on a row per rule that occurs.
    used = sorted({r["limiting_rule"] for r in rows})
    row_of = {code: i for i, code in enumerate(used)}
    axs[6].step(t, [row_of[r["limiting_rule"]] for r in rows], where="post", color="tab:green")
    axs[6].set_yticks(range(len(used)))
    axs[6].set_yticklabels([RULES.get(c, str(c)) for c in used], fontsize=7)
    axs[6].set_ylabel("limiting rule")
    axs[6].set_xlabel("t [s]")
    axs[0].set_title(f"{sc.name}: time series and behaviour/segment timeline")
    fig.tight_layout()
    files.append(out_dir / f"{sc.name}_series.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)

    # 3. Grid occupancy over time and the driving-scene pattern heat map.
    fig, axs = plt.subplots(2, 1, figsize=(11, 8), gridspec_kw={"height_ratios": [1, 3]})
    g = np.array([[(r["grid8"] >> b) & 1 for b in range(8)] for r in rows]).T
    axs[0].imshow(g, aspect="auto", cmap="Greys", interpolation="nearest", extent=[t[0], t[-1], 7.5, -0.5])
    axs[0].set_yticks(range(8))
    axs[0].set_yticklabels(GRID_CELLS, fontsize=7)
    axs[0].set_title("9-cell grid occupancy (black = occupied)")
    p = np.array([r["pattern"] for r in rows]).T
    im = axs[1].imshow(p, aspect="auto", cmap="coolwarm", vmin=-1, vmax=1, interpolation="nearest",
                       extent=[t[0], t[-1], len(PATTERN_ROWS) - 0.5, -0.5])
    axs[1].set_yticks(range(len(PATTERN_ROWS)))
    axs[1].set_yticklabels(PATTERN_ROWS, fontsize=7)
    axs[1].set_xlabel("t [s]")
    axs[1].set_title("driving-scene pattern (normalised features, cf. paper Figs. 11, 13)")
    fig.colorbar(im, ax=axs[1])
    fig.tight_layout()
    files.append(out_dir / f"{sc.name}_pattern.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    return files

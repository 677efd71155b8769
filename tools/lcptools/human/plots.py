# SPDX-License-Identifier: Apache-2.0
"""Plots of `lcp human`: per-event overlays of the human and lcp lateral paths, histograms."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from lcptools.human.analyse import PAIRS, EventFigures  # noqa: E402


def overlay(ev_id: str, human: tuple[np.ndarray, np.ndarray], lcp: tuple[np.ndarray, np.ndarray] | None,
            t_start: float | None, ax: Any) -> None:
    ax.plot(human[0], human[1], color="k", lw=1.5, label="human (smoothed)")
    if lcp is not None:
        ax.plot(lcp[0], lcp[1], color="tab:red", lw=1.5, ls="--", marker="o", ms=3, label="lcp plan (preview)")
    if t_start is not None:
        ax.axvline(t_start, color="0.6", lw=0.8)
    ax.axvline(0.0, color="0.8", lw=0.8, ls=":")
    ax.set_title(ev_id, fontsize=7)
    ax.tick_params(labelsize=6)


def overlays(items: list[tuple[str, tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray] | None, float | None]],
             path: Path) -> Path:
    n = max(1, len(items))
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.2 * rows), squeeze=False)
    for ax, it in zip(axes.flat, items):
        overlay(*it, ax=ax)
    for ax in list(axes.flat)[len(items):]:
        ax.axis("off")
    axes[0][0].legend(fontsize=6)
    fig.supxlabel("t from the lane-line crossing [s]", fontsize=8)
    fig.supylabel("lateral offset from the origin lane centre [m]", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def histograms(figs: list[EventFigures], path: Path) -> Path:
    names = list(PAIRS)
    fig, axes = plt.subplots(2, 3, figsize=(12, 6))
    for ax, name in zip(axes.flat, names):
        hk, lk = PAIRS[name]
        h = [getattr(f, hk) for f in figs if getattr(f, hk) is not None]
        lc = [getattr(f, lk) for f in figs if getattr(f, lk) is not None]
        allv = h + lc
        if allv:
            bins = np.linspace(min(allv), max(allv) + 1e-9, 12)
            ax.hist(h, bins=bins, alpha=0.6, color="k", label=f"human (n={len(h)})")
            ax.hist(lc, bins=bins, alpha=0.6, color="tab:red", label=f"lcp (n={len(lc)})")
            ax.legend(fontsize=7)
        ax.set_title(name, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

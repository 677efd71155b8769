# SPDX-License-Identifier: Apache-2.0
"""`lcp report DIR`: one static HTML page for a results folder (no server, no internet).

A run folder (`lcp run`, `lcp sumo`): per run its metrics, the criteria, the
behaviour/segment timeline (inline SVG from the per-tick CSV), the figures and links to
the MCAP, candump log and CSV. A sweep folder (episodes.csv): the summary table, the
criteria, per-group distributions (box plots, lcp beside SUMO's driver), the failed and
flagged episodes with their kept files and the command that reproduces each; every kept
episode gets a page of its own. Figures are PNG files in the folder, linked relatively;
styles are inline, there is no script.
"""

from __future__ import annotations

import csv
import html
import json
import sys
from pathlib import Path
from typing import Any

from lcptools.evaluate import BEH_NAMES, SEG_NAMES

STYLE = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;margin:24px;color:#222;max-width:1400px}
h1{font-size:22px;margin-bottom:4px} h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccc}
h3{font-size:15px;margin:18px 0 6px}
table{border-collapse:collapse;font-size:12px;margin:6px 0 12px}
th,td{border:1px solid #ccc;padding:3px 6px;text-align:right;white-space:nowrap}
th{background:#f0f0f0;white-space:normal;max-width:90px;vertical-align:bottom} td.l,th.l{text-align:left}
.scroll{overflow-x:auto}
.ok{color:#161;font-weight:600} .bad{color:#b00;font-weight:600}
img.fig{max-width:100%;border:1px solid #ddd;margin:6px 0}
code{background:#f4f4f4;padding:2px 4px;font-size:12px;white-space:pre-wrap;word-break:break-all}
.muted{color:#777;font-size:12px} .legend span{display:inline-block;margin-right:10px;font-size:12px}
.sw{display:inline-block;width:11px;height:11px;margin-right:3px;vertical-align:middle}
"""
#: Colours of the timeline bands (by enum value).
PALETTE = ["#4c78a8", "#f58518", "#54a24b", "#e45756", "#72b7b2", "#b279a2", "#ff9da6", "#9d755d", "#bab0ac"]

RUN_KEYS = ["scenario", "driver", "passed", "success", "end", "first_behaviour", "categories", "lane_change_start_s",
            "request_to_lateral_s", "lateral_duration_s", "complete_s", "final_lane", "aborted", "cancelled", "aborts",
            "collisions", "collisions_by_host", "collision", "new_follower_time_gap_s", "min_ttc_s",
            "peak_lon_accel_mps2", "peak_lat_accel_mps2", "peak_lon_jerk_mps3", "peak_lat_jerk_mps3",
            "max_switches_per_2s", "ticks", "sim_s"]
#: Distributions of a campaign (episodes.csv column, title).
DIST_METRICS = [("request_to_lateral_s", "request to lateral start [s]"),
                ("lateral_duration_s", "lateral duration [s]"),
                ("new_follower_time_gap_s", "new follower time gap [s]"),
                ("min_ttc_s", "min TTC [s]"), ("peak_lat_accel_mps2", "peak lateral accel [m/s²]"),
                ("peak_lon_jerk_mps3", "peak longitudinal jerk [m/s³]")]


class ReportError(Exception):
    pass


def esc(x: Any) -> str:
    return html.escape(str(x), quote=True)


def fmt(v: Any) -> str:
    if v is None or v == "":
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.2f}"
    if isinstance(v, list):
        return ",".join(str(x) for x in v) or "-"
    return str(v)


def page(title: str, body: str) -> str:
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{esc(title)}</title>"
            f"<style>{STYLE}</style></head><body>\n<h1>{esc(title)}</h1>\n{body}\n</body></html>\n")


def rel(p: str | Path, base: Path) -> str:
    q = Path(p)
    if not q.is_absolute():
        q = (base / q)
    try:
        return q.resolve().relative_to(base.resolve()).as_posix()
    except ValueError:
        return q.resolve().as_uri()


def table(head: list[str], rows: list[list[str]], left: int = 1) -> str:
    """rows are already HTML; the first `left` columns are left-aligned."""
    th = "".join(f"<th class=\"{'l' if i < left else ''}\">{h}</th>" for i, h in enumerate(head))
    tr = "".join("<tr>" + "".join(f"<td class=\"{'l' if i < left else ''}\">{c}</td>" for i, c in enumerate(r))
                 + "</tr>\n" for r in rows)
    return f"<div class=\"scroll\"><table><thead><tr>{th}</tr></thead><tbody>\n{tr}</tbody></table></div>"


# ---- a run folder ---------------------------------------------------------------------

def run_metrics(folder: Path) -> list[dict[str, Any]]:
    """The per-run metrics JSON files of a folder (lcp run, lcp sumo per driver)."""
    out = []
    for p in sorted(folder.glob("*.json")):
        try:
            m = json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            continue
        if isinstance(m, dict) and ("scenario" in m or "driver" in m):
            m["_stem"] = p.stem
            out.append(m)
    return out


def read_ticks(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def timeline_svg(ticks: list[dict[str, str]], width: int = 1100) -> str:
    """Segment and behaviour over time as two colour bands, with their legends."""
    if not ticks or "segment" not in ticks[0]:
        return ""
    t = [float(r["t"]) for r in ticks]
    t0, t1 = t[0], max(t[-1], t[0] + 1e-6)
    x0, w = 90, width - 100
    bands = [("segment", SEG_NAMES), ("behaviour", BEH_NAMES)]
    parts = [f'<svg class="timeline" xmlns="http://www.w3.org/2000/svg" width="{width}" height="96" '
             f'role="img" aria-label="behaviour and segment timeline">']
    legends = []
    for b, (col, names) in enumerate(bands):
        y = 8 + b * 34
        parts.append(f'<text x="0" y="{y + 17}" font-size="12">{col}</text>')
        vals = [int(float(r[col])) if r[col] not in ("", None) else -1 for r in ticks]
        i = 0
        while i < len(vals):
            j = i
            while j + 1 < len(vals) and vals[j + 1] == vals[i]:
                j += 1
            ta, tb = t[i], t[j + 1] if j + 1 < len(t) else t1
            if vals[i] >= 0:
                xa = x0 + (ta - t0) / (t1 - t0) * w
                xb = x0 + (tb - t0) / (t1 - t0) * w
                name = names.get(vals[i], str(vals[i]))
                parts.append(f'<rect x="{xa:.1f}" y="{y}" width="{max(xb - xa, 0.5):.1f}" height="26" '
                             f'fill="{PALETTE[vals[i] % len(PALETTE)]}"><title>{esc(col)} {esc(name)} '
                             f'{ta:.2f}-{tb:.2f} s</title></rect>')
            i = j + 1
        seen = sorted({v for v in vals if v >= 0})
        legends.append(f"<div class=\"legend\"><b>{esc(col)}:</b> " + "".join(
            f'<span><i class="sw" style="background:{PALETTE[v % len(PALETTE)]}"></i>{esc(names.get(v, v))}</span>'
            for v in seen) + "</div>")
    for k in range(0, 11):
        xt = x0 + k / 10 * w
        parts.append(f'<text x="{xt:.1f}" y="92" font-size="10" text-anchor="middle">{t0 + k / 10 * (t1 - t0):.1f}</text>')
    parts.append("</svg>")
    return "".join(parts) + "".join(legends)


def run_section(m: dict[str, Any], folder: Path, out_base: Path) -> str:
    name = m.get("scenario") or m["_stem"]
    parts = [f"<h2 id=\"{esc(m['_stem'])}\">{esc(name)}{' - ' + esc(m['driver']) if 'driver' in m else ''}</h2>"]
    ok = m.get("passed", m.get("success"))
    if ok is not None:
        parts.append(f"<p class=\"{'ok' if ok else 'bad'}\">{'PASS' if ok else 'FAIL'}"
                     f"{' (' + esc(m.get('end')) + ')' if m.get('end') else ''}</p>")
    if m.get("criteria"):
        parts.append(table(["criterion", "ok", "detail"], [
            [esc(c["criterion"]), f"<span class=\"{'ok' if c['ok'] else 'bad'}\">{'met' if c['ok'] else 'MISSED'}</span>",
             esc(c.get("detail", ""))] for c in m["criteria"]], left=3))
    arts = m.get("artifacts") or {}
    stem = m["_stem"]
    for kind, suffix in (("mcap", ".mcap"), ("csv", ".csv"), ("candump", ".candump.log")):
        if kind not in arts and (folder / f"{stem}{suffix}").exists():
            arts[kind] = str(folder / f"{stem}{suffix}")
    if arts:
        parts.append("<p>files: " + " · ".join(
            f"<a href=\"{esc(rel(p, out_base))}\">{esc(Path(p).name)}</a>" for _, p in sorted(arts.items()))
            + " <span class=\"muted\">(open the .mcap in Foxglove: docs/visualisation.md)</span></p>")
    if "csv" in arts and Path(arts["csv"]).exists():
        svg = timeline_svg(read_ticks(Path(arts["csv"])))
        if svg:
            parts.append("<h3>behaviour / segment timeline</h3>" + svg)
    plots = [Path(p) for p in m.get("plots", [])] or sorted(folder.glob(f"{stem}_*.png"))
    for p in plots:
        p = p if p.is_absolute() else folder / p
        if p.exists():
            parts.append(f"<div><img class=\"fig\" src=\"{esc(rel(p, out_base))}\" alt=\"{esc(p.stem)}\"></div>")
    return "\n".join(parts)


def run_report(folder: Path, out_base: Path | None = None) -> str:
    out_base = out_base or folder
    ms = run_metrics(folder)
    if not ms:
        raise ReportError(f"{folder}: no run results here (no <run>.json from lcp run or lcp sumo, no episodes.csv)")
    keys = [k for k in RUN_KEYS if any(k in m for m in ms)]
    rows = [[f"<a href=\"#{esc(m['_stem'])}\">{esc(m['_stem'])}</a>"] + [esc(fmt(m.get(k))) for k in keys]
            for m in ms]
    body = [f"<p class=\"muted\">{esc(folder)}: {len(ms)} run(s)</p>", "<h2>metrics</h2>",
            table(["run"] + [esc(k) for k in keys], rows, left=2)]
    body += [run_section(m, folder, out_base) for m in ms]
    return page(f"lcp report: {folder.name}", "\n".join(body))


# ---- a sweep folder -------------------------------------------------------------------

def _num(v: str | None) -> float | None:
    if v is None or v == "":
        return None
    try:
        x = float(v)
    except ValueError:
        return None
    return x if x == x else None


def distributions(rows: list[dict[str, str]], path: Path, title: str) -> Path:
    """Box plots per group of the campaign's metrics, lcp beside SUMO's driver."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lcptools.sumo.sweep import group_of

    groups = sorted({group_of(r) for r in rows})
    drivers = sorted({r["driver"] for r in rows})
    colors = {"lcp": "#e45756", "sumo": "#4c78a8"}
    ncol = 3
    nrow = (len(DIST_METRICS) + ncol - 1) // ncol
    fig, axs = plt.subplots(nrow, ncol, figsize=(16, max(3.2, 0.5 * len(groups) + 1.6) * nrow), squeeze=False)
    width = 0.8 / max(1, len(drivers))
    for ax, (col, name) in zip(axs.flat, DIST_METRICS):
        for j, d in enumerate(drivers):
            data, pos = [], []
            for i, g in enumerate(groups):
                xs = [x for x in (_num(r.get(col)) for r in rows if group_of(r) == g and r["driver"] == d)
                      if x is not None]
                if xs:
                    data.append(xs)
                    pos.append(i + (j - (len(drivers) - 1) / 2) * width)
            if data:
                bp = ax.boxplot(data, positions=pos, widths=width * 0.9, vert=False, patch_artist=True,
                                manage_ticks=False, flierprops={"markersize": 3})
                for b in bp["boxes"]:
                    b.set_facecolor(colors.get(d, "0.7"))
                    b.set_alpha(0.7)
                ax.plot([], [], "s", color=colors.get(d, "0.7"), label=d)
        ax.set_yticks(range(len(groups)))
        ax.set_yticklabels([g[:38] for g in groups], fontsize=7)
        ax.set_title(name, fontsize=9)
        ax.grid(axis="x", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in list(axs.flat)[len(DIST_METRICS):]:
        ax.axis("off")
    fig.suptitle(f"{title}: distributions per group (box: quartiles, whiskers 1.5 IQR)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def sweep_report(folder: Path) -> str:
    from lcptools.sumo.sweep import MD_COLUMNS, read_rows

    rows = read_rows(folder / "episodes.csv")
    if not rows:
        raise ReportError(f"{folder}/episodes.csv has no episodes")
    summary = json.loads((folder / "summary.json").read_text()) if (folder / "summary.json").exists() else None
    name = folder.name
    body = [f"<p class=\"muted\">{esc(folder)}: {len(rows)} episodes</p>"]
    if summary is not None:
        head = ["group", "driver"] + [esc(h) for _, h in MD_COLUMNS]
        trs = []
        for g, by in list(summary["groups"].items()) + [("total", summary["total"])]:
            for d, st in by.items():
                trs.append([esc(g), esc(d)] + [esc(fmt(st.get(k))) for k, _ in MD_COLUMNS])
        body += ["<h2>summary</h2>", table(head, trs, left=2)]
        if summary.get("criteria"):
            body.append(table(["criterion", "ok", "detail"], [
                [esc(c["criterion"]), f"<span class=\"{'ok' if c['ok'] else 'bad'}\">"
                 f"{'met' if c['ok'] else 'MISSED'}</span>", esc(c["detail"])] for c in summary["criteria"]], left=3))
    # The sweep's own distributions figure, or one made now (a sweep run with --no-plots).
    dists = sorted(folder.glob("*_distributions.png")) or [
        distributions(rows, folder / "report_distributions.png", f"campaign {name}")]
    body.append("<h2>distributions</h2>")
    for p in dists:
        body.append(f"<div><img class=\"fig\" src=\"{esc(p.name)}\" alt=\"distributions\"></div>")
    for p in sorted(folder.glob("*_summary.png")):
        body.append(f"<div><img class=\"fig\" src=\"{esc(p.name)}\" alt=\"{esc(p.stem)}\"></div>")
    flagged = [r for r in rows if r.get("flag")]
    body.append(f"<h2>failed and flagged episodes ({len(flagged)})</h2>")
    if not flagged:
        body.append("<p>none</p>")
    trs = []
    for r in sorted(flagged, key=lambda r: (r["driver"], r["key"])):
        links = "-"
        if r.get("kept") and (folder / r["kept"]).is_dir():
            d = folder / r["kept"]
            (d / "index.html").write_text(run_report(d))
            links = " ".join(f"<a href=\"{esc(rel(p, folder))}\">{esc(p.suffix.lstrip('.') or p.name)}</a>"
                             for p in [d / "index.html"] + sorted(q for q in d.iterdir() if q.name != "index.html"
                                                                  and q.suffix in (".mcap", ".csv", ".log", ".png")))
        trs.append([esc(r["key"]), esc(r["driver"]), esc(r["seed"]),
                    f"<span class=\"{'bad' if r['flag'].startswith('failed') else ''}\">{esc(r['flag'])}</span>",
                    links, f"<code>{esc(r.get('command', ''))}</code>"])
    if trs:
        body.append(table(["episode", "driver", "seed", "why", "files", "reproduce"], trs, left=6))
    return page(f"lcp report: campaign {name}", "\n".join(body))


def write(folder: Path) -> Path:
    if not folder.is_dir():
        raise ReportError(f"{folder}: no such folder")
    text = sweep_report(folder) if (folder / "episodes.csv").exists() else run_report(folder)
    out = folder / "index.html"
    out.write_text(text)
    return out


def main(args: Any) -> int:
    try:
        out = write(Path(args.dir))
    except ReportError as e:
        print(f"lcp report: {e}", file=sys.stderr)
        return 2
    print(f"lcp report: {out}")
    if args.screenshot:
        from lcptools import browser

        try:
            res = browser.load(out.resolve().as_uri(), screenshot=Path(args.screenshot))
        except browser.BrowserError as e:
            print(f"lcp report: {e}", file=sys.stderr)
            return 1
        for err in res.errors:
            print(f"lcp report: browser console: {err}", file=sys.stderr)
        print(f"lcp report: screenshot {args.screenshot} (headless chromium, {len(res.errors)} console errors)")
        return 1 if res.errors else 0
    return 0


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "report", help="write a static HTML report (index.html) for a run folder or a sweep folder",
        description="Write DIR/index.html: for a run folder (lcp run, lcp sumo) the metrics table, the criteria, "
        "the behaviour/segment timeline, the figures and links to each run's MCAP, candump log and CSV; for a "
        "sweep folder (lcp sweep) the summary table, the criteria, per-group distributions (lcp beside SUMO's "
        "driver) and the failed/flagged episodes with their kept files and the command that reproduces each. "
        "No server and no internet: open the file in a browser. Exit 2 when DIR holds no results.")
    p.add_argument("dir", help="results folder (lcp run/sumo --out, or an lcp sweep folder)")
    p.add_argument("--screenshot", metavar="PNG", help="render the page in headless chromium and save a PNG of its "
                   "top (exit 1 when the browser console shows an error, e.g. a figure that does not load)")
    p.set_defaults(func=main)

# SPDX-License-Identifier: Apache-2.0
"""`lcp human EVENTS_DIR` and `lcp fit EVENTS_DIR`: lcp against real human lane changes."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from tqdm import tqdm

from lcptools import jsonio
from lcptools import build as build_mod
from lcptools.paths import ROOT, ecu_binary

DEFAULT_DATA = ROOT / "data" / "ngsim-us101-lc"


def ensure_ecu(preset: str | None, tool: str = "lcp human") -> Path | None:
    """The preset's lcp-ecu, built when missing (lcptools.build: dev if built, else release)."""
    from lcptools import build

    try:
        return ecu_binary(build.resolve(preset, tool))
    except build.BuildError as e:
        print(e, file=sys.stderr)
        return None


def _fmt(x: Any, nd: int = 2) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return str(x)


def print_tables(summary: dict[str, Any]) -> None:
    ev = summary["events"]
    print(f"{'event':28s} {'dir':5s} {'human':11s} {'lcp':11s} {'T_h':>5s} {'T_lcp':>5s} {'dur_h':>5s} "
          f"{'dur_l':>5s} {'a_h':>5s} {'a_lcp':>5s} {'rmse':>5s} {'gapF_h':>6s} {'gapF_l':>6s}")
    for f in ev:
        label = f["human_label"] or ("(before)" if f["decided_before_window"] else "-")
        print(f"{f['event_id'][:28]:28s} {f['direction']:5s} {label:11s} {_fmt(f['lcp_choice']):11s} "
              f"{_fmt(f['human_quintic_T_s']):>5s} {_fmt(f['lcp_T_s']):>5s} {_fmt(f['human_lat_duration_s']):>5s} "
              f"{_fmt(f['lcp_lat_duration_s']):>5s} {_fmt(f['human_peak_alat_mps2']):>5s} "
              f"{_fmt(f['lcp_peak_alat_mps2']):>5s} {_fmt(f['lcp_path_rmse_m']):>5s} "
              f"{_fmt(f['human_gap_foll_m'], 1):>6s} {_fmt(f['lcp_gap_foll_m'], 1):>6s}")
    tot = summary["totals"]
    print(f"\n{tot['events']} events, {tot['complete']} complete, {tot['decided_before_window']} decided before "
          f"their window (no behaviour label); lcp started a change in {tot['lcp_started_in_scene']} scenes")
    print(f"\n{'figure (complete events)':26s} {'human median [p10-p90]':>26s} {'lcp median [p10-p90]':>26s}")
    for name in tot["human"]:
        h, lc = tot["human"][name], tot["lcp"][name]

        def cell(s: dict[str, Any]) -> str:
            if not s["n"]:
                return "-"
            return f"{s['median']:.2f} [{s['p10']:.2f}-{s['p90']:.2f}] n={s['n']}"
        print(f"{name:26s} {cell(h):>26s} {cell(lc):>26s}")
    r = tot["lcp"]["path_rmse_m"]
    if r["n"]:
        print(f"{'lcp path RMSE vs human [m]':26s} {'':>26s} {r['median']:.2f} [{r['p10']:.2f}-{r['p90']:.2f}] n={r['n']}")
    b = tot["behaviour"]
    print(f"\nbehaviour before the lateral motion ({b['labelled']} labelled events): lcp agrees with the human in "
          f"{b['agree']}/{b['labelled']}" + (f" = {b['agreement']:.2f}, 95 % CI [{b['agreement_95ci'][0]:.2f}-"
                                             f"{b['agreement_95ci'][1]:.2f}]" if b["labelled"] else ""))
    cols = ["lane_change", "wait", "accelerate", "decelerate", "none"]
    corner = "human/lcp"
    print(f"{corner:12s} " + " ".join(f"{c[:10]:>10s}" for c in cols))
    for h, row in b["confusion"].items():
        print(f"{h:12s} " + " ".join(f"{row[c]:>10d}" for c in cols))


def main_human(args: Any) -> int:
    from lcptools.human import plots, run
    from lcptools.human.events import HumanDataError, load_events

    if args.config is not None and not Path(args.config).is_file():
        print(f"lcp human: {args.config}: no such config file", file=sys.stderr)
        return 2
    try:
        events = load_events(args.events_dir, set(args.event) if args.event else None)
    except HumanDataError as e:
        print(f"lcp human: {e}", file=sys.stderr)
        return 2
    ecu = ensure_ecu(args.preset)
    if ecu is None:
        return 1
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=len(events), desc="lcp human", unit="event", file=sys.stderr)
    try:
        results = run.run_events(events, ecu, args.config, out, progress=bar.update)
    except Exception as e:  # lcp-ecu refused the config, or died: its own message
        bar.close()
        print(f"lcp human: {e}", file=sys.stderr)
        return 1
    bar.close()
    pf = _pattern_future(args.config)
    summary = run.summary(results, str(args.events_dir), args.config, pf)
    print_tables(summary)
    run.write_json(out / "human.json", summary)
    if not args.no_plots:
        items = [(r.figures.event_id, r.human_path, r.lcp_path, r.figures.human_t_lat_start_s)
                 for r in results if r.figures.complete]
        p1 = plots.overlays(items, out / "overlay.png")
        p2 = plots.histograms([r.figures for r in results], out / "histograms.png")
        print(f"\nwrote {out / 'human.json'}, {p1}, {p2}")
    return 0


def _pattern_future(config: str | None) -> int:
    if config is None:
        return 1
    for ln in Path(config).read_text().splitlines():
        k, _, v = ln.partition("#")[0].partition("=")
        if k.strip() == "pattern_future":
            return int(float(v))
    return 1


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "human", help="replay real human lane changes (NGSIM) through lcp-ecu and compare lcp with the humans",
        description="Each event of EVENTS_DIR (the layout of data/ngsim-us101-lc/README.md) becomes "
        "lcp inputs (host = the lane changer as recorded, objects = its recorded neighbours, the request raised "
        "1 s after the window's first sample) and is replayed through lcp-ecu over the stream transport in "
        "observe mode (lcp plans and reports; the recorded host moves as recorded). Prints per event and in total "
        "the human's behaviour before the lateral motion vs lcp's choice (confusion matrix, agreement with a 95 % "
        "interval), lateral duration, quintic T, peak lateral acceleration / jerk, the RMSE of lcp's planned "
        "path against the human's, and the target-lane gaps. --out gets human.json, overlay.png, histograms.png. "
        "Exit 0 when it ran, 1 on a runtime error, 2 on bad data or options.")
    p.add_argument("events_dir", nargs="?", default=str(DEFAULT_DATA),
                   help="events folder (default data/ngsim-us101-lc, the NGSIM training split)")
    p.add_argument("--config", help="lcp-ecu config file (default: lcp's defaults), e.g. the output of lcp fit")
    p.add_argument("--event", action="append", metavar="EVENT_ID", help="only this event (repeatable)")
    build_mod.add_preset_argument(p)
    p.add_argument("--out", default=str(ROOT / "out" / "human"), help="results folder (default out/human)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.set_defaults(func=main_human)


def main_fit(args: Any) -> int:
    import datetime
    import json

    import numpy as np

    from lcptools.human import analyse, fit, run
    from lcptools.human.events import HumanDataError, load_events

    try:
        events = load_events(args.events_dir)
    except HumanDataError as e:
        print(f"lcp fit: {e}", file=sys.stderr)
        return 2
    ecu = ensure_ecu(args.preset, "lcp fit")
    if ecu is None:
        return 1
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    grid = tuple(args.w_time_grid) if args.w_time_grid else fit.W_TIME_GRID
    # --- motion
    bar = tqdm(total=len(events) * len(grid), desc="lcp fit: motion", unit="pass", file=sys.stderr)
    samples = fit.motion_samples(events, ecu, None, work, grid, progress=bar.update)
    bar.close()
    if not samples:
        print("lcp fit: no complete, unstaged lane change to fit the motion on", file=sys.stderr)
        return 2
    print(f"motion: {len(samples)} complete, unstaged lane changes; loss = (log median dur ratio)^2 + "
          f"(log median peak accel ratio)^2; rms = per-event RMS of the same log errors")
    print(f"{'w_time':>7s} {'loss':>7s} {'rms':>6s} {'med dur lcp/h':>14s} {'med acc lcp/h':>14s} {'med T lcp':>10s}")
    for w in grid:
        rd = [s.lcp[w][0] / s.dur_h for s in samples if w in s.lcp]
        ra = [s.lcp[w][1] / s.acc_h for s in samples if w in s.lcp]
        tt = [s.lcp[w][2] for s in samples if w in s.lcp]
        print(f"{w:7g} {fit.motion_loss(samples, w):7.3f} {fit.motion_rms_log_error(samples, w):6.3f} "
              f"{np.median(rd):14.2f} {np.median(ra):14.2f} "
              f"{np.median(tt):10.2f}")
    w_best = fit.best_w(samples, grid)
    cv = fit.motion_cv(samples, grid)
    print(f"fitted w_time = {w_best:g} (w_jerk 1): training loss {fit.motion_loss(samples, w_best):.3f}; "
          f"{cv['k']}-fold CV loss {cv['loss']:.3f}, held-out median duration ratio {cv['median_duration_ratio']:.2f}, "
          f"accel ratio {cv['median_accel_ratio']:.2f}, w_time per fold {cv['w_time_per_fold']}")
    # --- classifier
    bar = tqdm(total=len(events), desc="lcp fit: scenes", unit="event", file=sys.stderr)
    results = run.run_events(events, ecu, None, work, progress=bar.update)
    bar.close()
    rows0, _cols = fit.default_rows(ecu)
    idx = [fit.ROW_NAMES.index(r) for r in fit.FIT_ROWS]
    theta0 = rows0[idx, :]
    ksum = 1.0  # defaults: pattern_future 1, kernel total 1 (future columns taken = now)
    X, y, ids = [], [], []
    for r in results:
        if r.figures.human_label is not None and r.pattern_at_request is not None:
            X.append(fit.features(r.pattern_at_request, ksum))
            y.append(fit.BEH_INDEX[r.figures.human_label])
            ids.append(r.figures.event_id)
    report: dict[str, Any] = {"data": str(args.events_dir), "date": datetime.date.today().isoformat(),
                              "motion": {"events": [s.event_id for s in samples], "grid": list(grid),
                                         "loss": {str(w): fit.motion_loss(samples, w) for w in grid},
                                         "w_time": w_best, "cv": cv}}
    fitted_rows: dict[str, list[float]] = {}
    if len(y) >= 4:
        Xa, ya = np.array(X), np.array(y)
        counts = np.bincount(ya, minlength=4)
        loo = {lam: fit.loo_accuracy(Xa, ya, theta0, lam) for lam in fit.LAMBDAS}
        lam = max(fit.LAMBDAS, key=lambda v: (round(loo[v], 9), v))
        theta = fit.fit_logistic(Xa, ya, theta0, lam)
        train_acc = float(np.mean(fit.predict(Xa, theta) == ya))
        prior_acc = float(np.mean(fit.predict(Xa, theta0) == ya))
        k_loo = int(round(loo[lam] * len(ya)))
        lo, hi = analyse.wilson(k_loo, len(ya))
        print(f"\nclassifier: {len(ya)} labelled events (lane_change/wait/accelerate/decelerate = "
              f"{'/'.join(str(int(c)) for c in counts)}), {len(fit.FIT_ROWS)} rows x 4 behaviours = "
              f"{4 * len(fit.FIT_ROWS)} weights, L2 towards lcp's defaults")
        print("  lambda   LOO accuracy")
        for v in fit.LAMBDAS:
            print(f"  {v:6g}   {loo[v]:.2f}" + ("  <- chosen" if v == lam else ""))
        print(f"  training accuracy {train_acc:.2f}; leave-one-out {loo[lam]:.2f} (95 % CI [{lo:.2f}-{hi:.2f}]); "
              f"lcp's default rows on the same features {prior_acc:.2f}; majority class {counts.max() / len(ya):.2f}")
        fitted_rows = {name: [float(v) for v in theta[i]] for i, name in enumerate(fit.FIT_ROWS)}
        report["classifier"] = {"events": ids, "labels": [fit.BEHAVIOURS[int(v)] for v in ya],
                                "rows": list(fit.FIT_ROWS), "lambda": lam, "loo": {str(k): v for k, v in loo.items()},
                                "train_accuracy": train_acc, "default_accuracy": prior_acc,
                                "loo_95ci": [lo, hi], "fitted_rows": fitted_rows}
    else:
        print(f"\nclassifier: only {len(y)} labelled events: W not fitted")
    header = [f"lcp fit on {args.events_dir} ({len(events)} events), {report['date']}",
              f"motion: w_time fitted on {len(samples)} complete unstaged lane changes "
              f"({cv['k']}-fold CV loss {cv['loss']:.3f})"]
    if "classifier" in report:
        c = report["classifier"]
        header.append(f"classifier: {len(c['events'])} labelled events, rows {', '.join(fit.FIT_ROWS)}; "
                      f"lambda {c['lambda']:g}; LOO accuracy {c['loo'][str(c['lambda'])]:.2f}")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fit.write_config(out, header, w_best, fitted_rows if not args.motion_only else {})
    (work / "fit_report.json").write_text(jsonio.dumps(report, indent=1) + "\n")
    print(f"\nwrote {out} (lcp-ecu --config) and {work / 'fit_report.json'}")
    return 0


def add_fit_parser(sub: Any) -> None:
    p = sub.add_parser(
        "fit", help="fit w_time (lateral motion) and the classifier W to human lane changes; write a config",
        description="Fits eq. (7)'s w_time (w_jerk 1) so lcp-ecu's lateral duration and peak lateral acceleration "
        "match the complete human lane changes of EVENTS_DIR, measured the same way on both (k-fold CV), and the "
        "classifier W (12 pattern rows x 4 behaviours, multinomial logistic regression with L2 towards lcp's "
        "defaults, lambda by leave-one-out) on the events whose behaviour before the lateral motion is labelled. "
        "Writes an lcp-ecu --config file (--out) and fit_report.json (--work). Exit 0 when it ran, 1 on a "
        "runtime error, 2 on bad data.")
    p.add_argument("events_dir", nargs="?", default=str(DEFAULT_DATA),
                   help="events folder (default data/ngsim-us101-lc, the NGSIM training split)")
    p.add_argument("--out", default=str(ROOT / "out" / "fit" / "fitted.cfg"), help="config file to write "
                   "(default out/fit/fitted.cfg)")
    p.add_argument("--work", default=str(ROOT / "out" / "fit"), help="work / report folder (default out/fit)")
    p.add_argument("--w-time-grid", type=float, nargs="+", metavar="W", help="w_time values to try "
                   "(default 0.5 .. 20)")
    p.add_argument("--motion-only", action="store_true", help="write only the motion weights (not W)")
    build_mod.add_preset_argument(p)
    p.set_defaults(func=main_fit)

# SPDX-License-Identifier: Apache-2.0
"""`lcp report`: the HTML page of a run folder and of a sweep folder, rendered by headless
Chromium (Debian's chromium, over the DevTools protocol): the figures load, the timeline
is drawn, the console has no error, and a screenshot is taken."""

from __future__ import annotations

import csv
import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from lcptools import browser
from lcptools.paths import ROOT

HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
#: What the page reports about itself once loaded (evaluated in the browser).
PROBE = """(() => ({
  images: [...document.images].map(i => ({src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0,
                                           w: i.naturalWidth})),
  timelines: [...document.querySelectorAll('svg.timeline')].map(s => s.querySelectorAll('rect').length),
  tables: document.querySelectorAll('table').length,
  links: [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')),
  codes: [...document.querySelectorAll('code')].map(c => c.textContent),
  title: document.title,
}))()"""


def lcp(*args: str, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    return subprocess.run([sys.executable, "-m", "lcptools", *args], capture_output=True, text=True, timeout=timeout,
                          env=env, cwd=ROOT)


def png_size(p: Path) -> tuple[int, int]:
    head = p.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", head[16:24])
    return w, h


def test_the_checker_sees_a_broken_page(tmp_path: Path) -> None:
    page = tmp_path / "bad.html"
    page.write_text("<!DOCTYPE html><html><body><img src=\"missing.png\"><script>console.error('x')</script>"
                    "</body></html>")
    res = browser.load(page.as_uri())
    assert any("ERR_FILE_NOT_FOUND" in e for e in res.errors) and any("console.error" in e for e in res.errors)


def test_run_report_renders(tmp_path: Path) -> None:
    out = tmp_path / "run"
    r = lcp("run", str(ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    shot = tmp_path / "run.png"
    r = lcp("report", str(out), "--screenshot", str(shot))
    assert r.returncode == 0, r.stdout + r.stderr
    res = browser.load((out / "index.html").as_uri(), script=PROBE)
    assert res.errors == []
    v = res.value
    m = json.loads((out / "fig12a_wait.json").read_text())
    assert sorted(i["src"] for i in v["images"]) == sorted(Path(p).name for p in m["plots"]) and len(v["images"]) == 4
    assert all(i["ok"] and i["w"] > 500 for i in v["images"])
    # The timeline: one band per run of equal segment / behaviour values in the CSV.
    with (out / "fig12a_wait.csv").open() as f:
        ticks = list(csv.DictReader(f))
    runs = sum(1 for col in ("segment", "behaviour") for a, b in zip([None] + ticks, ticks)
               if a is None or a[col] != b[col])
    assert v["timelines"] == [runs] and runs >= 6
    assert {"fig12a_wait.mcap", "fig12a_wait.csv", "fig12a_wait.candump.log"} <= set(v["links"])
    assert png_size(shot) == (1280, 900)


def test_sweep_report_lists_failures_with_their_command(tmp_path: Path) -> None:
    camp = tmp_path / "rep.yaml"
    camp.write_text(f"name: rep\nworlds: [{HIGHWAY}]\nseeds: [5, 6]\ndrivers: [lcp, sumo]\n"
                    "grid: {duration_s: [4, 14], traffic.flow_vph_per_lane: [700], request.at_s: [1]}\n"
                    "criteria: {collisions: 0}\n")
    out = tmp_path / "sweep"
    r = lcp("sweep", str(camp), "--out", str(out), "-j", "2")
    assert r.returncode in (0, 1), r.stderr[-2000:]
    r = lcp("report", str(out))
    assert r.returncode == 0, r.stderr
    with (out / "episodes.csv").open() as f:
        rows = list(csv.DictReader(f))
    flagged = [x for x in rows if x["flag"]]
    assert flagged, "the 4 s episodes cannot finish their change"
    res = browser.load((out / "index.html").as_uri(), script=PROBE, screenshot=tmp_path / "sweep.png")
    assert res.errors == []
    v = res.value
    srcs = {i["src"] for i in v["images"]}
    assert {"rep_distributions.png", "rep_summary.png"} <= srcs and all(i["ok"] for i in v["images"])
    # Every failed or flagged episode: its command, and a page of its own that renders.
    assert sorted(v["codes"]) == sorted(x["command"] for x in flagged)
    for x in flagged:
        page = f"{x['kept']}/index.html"
        assert page in v["links"]
        sub = browser.load((out / page).as_uri(), script=PROBE)
        assert sub.errors == [] and len(sub.value["images"]) == 3 and all(i["ok"] for i in sub.value["images"])
        assert any(h.endswith(".mcap") for h in sub.value["links"])


def test_report_of_an_empty_folder_is_a_clear_error(tmp_path: Path) -> None:
    r = lcp("report", str(tmp_path))
    assert r.returncode == 2 and "lcp report:" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("name", ["nope"])
def test_report_of_a_missing_folder(tmp_path: Path, name: str) -> None:
    r = lcp("report", str(tmp_path / name))
    assert r.returncode == 2 and "no such folder" in r.stderr

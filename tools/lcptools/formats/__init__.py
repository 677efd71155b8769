# SPDX-License-Identifier: Apache-2.0
"""Scenario formats lcp reads besides its YAML: OpenSCENARIO (.xosc, on OpenDRIVE roads) and
CommonRoad (.xml). load() picks the reader by the file's suffix."""

from __future__ import annotations

from pathlib import Path

from lcptools import scenario

SUFFIXES = (".yaml", ".yml", ".xosc", ".xml")


def load(path: str | Path, host: str | None = None, request: str | None = None) -> scenario.Scenario:
    """The lcp Scenario of a YAML, OpenSCENARIO or CommonRoad file (ScenarioError on a bad
    one). host: the OpenSCENARIO entity name or CommonRoad obstacle id that is the host;
    request: left | right (CommonRoad; default from the goal region)."""
    p = Path(path)
    suf = p.suffix.lower()
    if suf == ".xosc":
        from lcptools.formats import xosc

        if request is not None:
            raise scenario.ScenarioError(f"{p}: --request is for CommonRoad files (an OpenSCENARIO host's request "
                                         "is its LaneChangeAction)")
        return xosc.load(p, host=host)
    if suf == ".xml":
        from lcptools.formats import commonroad

        return commonroad.load(p, host=host, request=request)
    if host is not None or request is not None:
        raise scenario.ScenarioError(f"{p}: --host and --request are for OpenSCENARIO and CommonRoad files")
    return scenario.load(p)

# SPDX-License-Identifier: Apache-2.0
"""Strict JSON for every file the tools write: a non-finite float is written as null.

Python's json writes `Infinity` and `NaN` by default, which is not JSON (RFC 8259:
JavaScript's JSON.parse and most parsers reject it). Every writer goes through here.
"""

from __future__ import annotations

import json
import math
from typing import Any


def finite(obj: Any) -> Any:
    """obj with every non-finite float replaced by None (recursively through dicts, lists, tuples)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite(v) for v in obj]
    return obj


def _default(o: Any) -> Any:
    """numpy scalars become Python numbers (then made finite); anything else its str."""
    if getattr(o, "ndim", 0) and hasattr(o, "tolist"):  # an array
        return finite(o.tolist())
    if hasattr(o, "item"):  # a numpy scalar
        return finite(o.item())
    return str(o)


def dumps(obj: Any, **kw: Any) -> str:
    """json.dumps, strict: non-finite floats as null, allow_nan=False as the guard."""
    return json.dumps(finite(obj), allow_nan=False, default=_default, **kw)


def _reject(name: str) -> Any:
    raise ValueError(f"not JSON: {name}")


def loads_strict(text: str) -> Any:
    """json.loads that rejects Infinity, -Infinity and NaN (what a strict parser does)."""
    return json.loads(text, parse_constant=_reject)

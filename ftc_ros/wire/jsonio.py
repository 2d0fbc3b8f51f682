"""Strict JSON out: every undefined number (NaN, infinity) is written as ``null``.

``json.dumps`` writes ``NaN`` by default, which ``jq``, JavaScript's ``JSON.parse`` and every
strict parser refuse; the contract's JSON is strict.
"""

from __future__ import annotations

import json
import math
from typing import Any


def finite_or_none(obj: Any) -> Any:
    """``obj`` with every non-finite float (also inside dicts, lists, tuples) replaced by None."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_or_none(v) for v in obj]
    return obj


def dumps(obj: Any, indent: int | None = 1) -> str:
    """Strict JSON text of ``obj`` (raises on anything that still is not JSON)."""
    return json.dumps(finite_or_none(obj), indent=indent, allow_nan=False)

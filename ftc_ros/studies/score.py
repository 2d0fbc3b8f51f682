"""The benchmark's overall score: absolute per law, so adding a law changes no other law's score.

Per draw and metric, the law's value is compared with the protocol's reference law on the same draw:
``log10(law / reference)``, clipped to [-cap, cap]; a failed run of the law counts +cap, a failed run
of the reference (the law's not) -cap, both failed 0. Per scenario the weighted mean over the
protocol's metrics of the draws' mean; overall the mean over scenarios. 0 is the reference's own
score; lower is better; -1 is ten times better than the reference on every metric.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def draw_ratio(value: float | None, failed: bool, ref: float | None, ref_failed: bool, cap: float) -> float | None:
    """One draw's clipped log10 ratio to the reference (None: the metric is not defined for this draw)."""
    if failed and ref_failed:
        return 0.0
    if failed:
        return cap
    if ref_failed:
        return -cap
    if value is None or ref is None or not (math.isfinite(value) and math.isfinite(ref)):
        return None
    if value <= 0 and ref <= 0:
        return 0.0
    if ref <= 0:
        return cap
    if value <= 0:
        return -cap
    return float(np.clip(math.log10(value / ref), -cap, cap))


def scenario_score(rows: dict[int, dict], ref_rows: dict[int, dict], metrics: dict[str, float],
                   cap: float) -> float | None:
    """A law's score on one scenario: rows by draw k, the reference's by draw k."""
    total, weight = 0.0, 0.0
    for name, w in metrics.items():
        ratios = [draw_ratio(r.get(name), bool(r.get("failed")), ref_rows[k].get(name), bool(ref_rows[k].get("failed")),
                             cap) for k, r in rows.items() if k in ref_rows]
        ratios = [x for x in ratios if x is not None]
        if ratios:
            total, weight = total + w * float(np.mean(ratios)), weight + w
    return total / weight if weight else None


def overall_scores(rows: list[dict[str, Any]], scoring: dict[str, Any]) -> dict[str, Any]:
    """Every law's score per scenario and overall (the mean over the scenarios it ran), from result rows."""
    ref, metrics, cap = scoring["reference_law"], dict(scoring["metrics"]), float(scoring.get("cap", 2.0))
    by: dict[tuple[str, str], dict[int, dict]] = {}
    for r in rows:
        if r.get("refused") is not True:
            by.setdefault((r["law"], r["scenario"]), {})[int(r["k"])] = r
    scenarios = list(dict.fromkeys(s for _, s in by))
    out: dict[str, Any] = {"reference_law": ref, "metrics": metrics, "cap": cap, "laws": {}}
    for law in dict.fromkeys(law for law, _ in by):
        per = {s: scenario_score(by[(law, s)], by.get((ref, s), {}), metrics, cap) for s in scenarios
               if (law, s) in by and (ref, s) in by}
        known = [v for v in per.values() if v is not None]
        out["laws"][law] = {"score": float(np.mean(known)) if known else None, "per_scenario": per,
                            "scenarios": len(known)}
    # like with like: the mean over the scenarios every law was scored on (an entry refused on a robot has
    # fewer, and its own mean is over other scenarios than another's)
    scored = [{s for s, v in entry["per_scenario"].items() if v is not None} for entry in out["laws"].values()]
    common = sorted(set.intersection(*scored)) if scored else []
    out["common_scenarios"] = common
    for entry in out["laws"].values():
        entry["score_common"] = float(np.mean([entry["per_scenario"][s] for s in common])) if common else None
    return out

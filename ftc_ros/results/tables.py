"""Markdown tables of results, next to the paper's Table 2 where the run is the paper's scenario."""

from __future__ import annotations

import math

from ..laws import LAW_TITLES
from ..params.paper import TABLE2


def number(x, fmt: str = ".3e") -> str:
    """A table cell: ``n/a`` for an undefined metric (None, NaN), else ``x`` in ``fmt``."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return format(x, fmt)


def _label(run: dict) -> str:
    title = run.get("title") or run["control_law"]
    return LAW_TITLES.get(title, title)


def _cell(run: dict, joint: str) -> str:
    """The run's own MSE (a bag's number over ROS, the single run in simulate) / the paper's (ratio)."""
    ours = run["mse"][joint]
    text = number(ours)
    if not run.get("comparable_to_paper", True):
        return f"{text} / not compared"
    paper = TABLE2.get(run["control_law"], {}).get(joint)
    if paper is None or ours is None or not math.isfinite(ours):
        return f"{text} / -"
    return f"{text} / {paper:.3e} (x{ours / paper:.2g})"


def _ensemble_cell(run: dict, joint: str) -> str:
    spread = run.get("ensemble", {})
    if not spread.get("shown"):
        return "-"
    return f"{number(spread['mean'][joint])} ± {number(spread['std'][joint], '.1e')}"


def table2_markdown(runs: list[dict]) -> str:
    """Table 2 layout: one row per joint, per law our MSE and the paper's, and their ratio.

    The MSE is the run's own (over ROS: the bag's). A law whose MSE is not defined to the printed
    precision (``ensemble.shown``) gets a separate, labelled column: the mean ± standard
    deviation of its in-process ensemble. A run that is not the paper's scenario
    (``comparable_to_paper`` false) is not set against the printed value; the notes under the
    table say why.
    """
    joints = list(runs[0]["mse"]) if runs else []
    columns = []   # (header, cell function)
    for r in runs:
        columns.append((f"{_label(r)} (ours / paper)", lambda j, r=r: _cell(r, j)))
        if r.get("ensemble", {}).get("shown"):
            columns.append((f"{_label(r)} ensemble (mean ± sd)", lambda j, r=r: _ensemble_cell(r, j)))
    rows = ["| joint | " + " | ".join(h for h, _ in columns) + " |", "| --- |" + " --- |" * len(columns)]
    rows += [f"| {j} | " + " | ".join(cell(j) for _, cell in columns) + " |" for j in joints]
    notes = table2_notes(runs)
    return "\n".join(rows + ([""] + notes if notes else []))


def table2_notes(runs: list[dict]) -> list[str]:
    """Why a run is not compared with the paper, and how its spread was measured."""
    notes = []
    for r in runs:
        if not r.get("comparable_to_paper", True):
            why = "; ".join(r.get("paper_differences", [])[:6])
            more = len(r.get("paper_differences", [])) - 6
            notes.append(f"- {_label(r)}: not the paper's scenario, so not compared with its Table 2: {why}"
                         + (f" (and {more} more)" if more > 0 else ""))
        if r.get("lost"):
            notes.append(f"- {_label(r)}: the bag misses messages ({'; '.join(r['lost'])}); the MSE is over what "
                         "was recorded")
        spread = r.get("ensemble", {})
        if spread.get("shown"):
            notes.append(f"- {_label(r)} ensemble: mean ± standard deviation over {spread['runs']} in-process runs "
                         f"with q(0) perturbed by {spread['perturbation']:g} rad (seed {spread['seed']}); the "
                         f"single run's MSE is not defined to the printed precision (largest relative spread "
                         f"{spread['max_relative_std']:.1e})")
    return notes


def metrics_markdown(runs: list[dict]) -> str:
    """Peaking and max errors per law (rad): before the fault, after it, and in its first 0.5 s."""
    rows = ["| law | max abs e before fault | max abs e after fault | peak abs e in 0.5 s after onset | "
            "error correlation before / after |", "| --- | --- | --- | --- | --- |"]
    fmt = lambda d: ", ".join(number(v, ".2e") for v in d.values())  # noqa: E731
    for r in runs:
        if "peak_abs_error_after_onset" in r:
            rows.append(f"| {_label(r)} | {fmt(r['max_abs_error_before_fault'])} | "
                        f"{fmt(r['max_abs_error_after_fault'])} | {fmt(r['peak_abs_error_after_onset'])} | "
                        f"{number(r['error_correlation_before_fault'], '.2f')} / "
                        f"{number(r['error_correlation_after_fault'], '.2f')} |")
    return "\n".join(rows)

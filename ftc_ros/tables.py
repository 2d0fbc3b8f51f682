"""Markdown tables of results next to the paper's Table 2."""

from __future__ import annotations

from .laws import LAW_TITLES
from .paper import TABLE2


def table2_markdown(runs: list[dict]) -> str:
    """Table 2 layout: one row per joint, per law our MSE and the paper's, and their ratio."""
    joints = list(runs[0]["mse"]) if runs else []
    head = "| joint | " + " | ".join(f"{LAW_TITLES.get(r['control_law'], r['control_law'])} (ours / paper)"
                                     for r in runs) + " |"
    rule = "| --- |" + " --- |" * len(runs)
    rows = [head, rule]
    for j in joints:
        cells = []
        for r in runs:
            ours = r["mse"][j]
            paper = TABLE2.get(r["control_law"], {}).get(j)
            cells.append(f"{ours:.3e} / {paper:.3e} (x{ours / paper:.2g})" if paper else f"{ours:.3e} / -")
        rows.append(f"| {j} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def metrics_markdown(runs: list[dict]) -> str:
    """Peaking and max errors per law (rad): before the fault, after it, and in its first 0.5 s."""
    rows = ["| law | max abs e before fault | max abs e after fault | peak abs e in 0.5 s after onset | "
            "error correlation before / after |", "| --- | --- | --- | --- | --- |"]
    fmt = lambda d: ", ".join(f"{v:.2e}" for v in d.values())  # noqa: E731
    for r in runs:
        if "peak_abs_error_after_onset" in r:
            rows.append(f"| {r['control_law']} | {fmt(r['max_abs_error_before_fault'])} | "
                        f"{fmt(r['max_abs_error_after_fault'])} | {fmt(r['peak_abs_error_after_onset'])} | "
                        f"{r['error_correlation_before_fault']:.2f} / {r['error_correlation_after_fault']:.2f} |")
    return "\n".join(rows)

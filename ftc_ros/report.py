"""The markdown report beside the figures: Table 2 next to the paper's, peaking, and the figures."""

from __future__ import annotations

from pathlib import Path

from .tables import metrics_markdown, table2_markdown


def write_report(runs: dict, summaries: list[dict], out_dir: Path, title: str, how: str) -> Path:
    """Figures 3-5 and ``report.md`` into ``out_dir``; returns the report's path."""
    from .figures import write_figures  # matplotlib: imported only when figures are drawn
    out_dir.mkdir(parents=True, exist_ok=True)
    figures = write_figures(runs, out_dir)
    lines = [f"# {title}", "", f"Made by `{how}`.", "",
             "## Table 2: MSE per joint (rad^2), ours / paper", "", table2_markdown(summaries), "",
             "Our arm's inertias are an assumption (Table 1 gives none; docs/arm-model.md) and some of the "
             "paper's values are missing (docs/reproduction.md), so the numbers differ from the printed ones.",
             ""]
    if any("peak_abs_error_after_onset" in s for s in summaries):
        lines += ["## Errors around the fault (rad, joints 1-3)", "", metrics_markdown(summaries), ""]
    lines += ["## Runs", ""]
    lines += [f"- `{s['control_law']}`: {s['samples']} samples, {s['duration_s']:g} s, source `{s['source']}`"
              for s in summaries]
    lines += ["", "## Figures", ""]
    captions = {"fig3": "Figure 3: tracking errors, with a zoom on the fault onset",
                "fig4": "Figure 4: synchronization (the joints' errors side by side)",
                "fig5": "Figure 5: online-updated NN weights"}
    for path in figures:
        lines += [f"### {captions[path.name[:4]]}", "", f"![{path.stem}]({path.name})", ""]
    report = out_dir / "report.md"
    report.write_text("\n".join(lines))
    return report

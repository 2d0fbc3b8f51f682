"""The markdown report beside the figures: what ran and what made it, Table 2, peaking, figures."""

from __future__ import annotations

from pathlib import Path

from . import provenance
from .tables import metrics_markdown, table2_markdown

CAPTIONS = {"fig3": "Figure 3: tracking errors |e| per joint (log scale), fault onset and run-time events marked",
            "fig4": "Figure 4: synchronization, the joints' errors side by side per law",
            "fig5": "Figure 5: the NN weights learned online, and their norm"}


def events_markdown(runs: dict) -> list[str]:
    """Parameter changes made while the runs ran (law switches, fault changes), with sim times."""
    lines = []
    for key, run in runs.items():
        for e in run.events:
            lines.append(f"- `{key}` at t = {e['t']:.3f} s: `{e['node']}` `{e['name']}` = `{e['value']!r}`")
    return lines


def write_report(runs: dict, summaries: list[dict], out_dir: Path, title: str, record: dict | str) -> Path:
    """Figures 3-5 and ``report.md`` into ``out_dir``; returns the report's path.

    ``record``: the provenance of the command that made the report (:func:`ftc_ros.results.provenance.collect`),
    or just its command line.
    """
    from .figures import write_figures  # matplotlib: imported only when figures are drawn
    out_dir.mkdir(parents=True, exist_ok=True)
    record = record if isinstance(record, dict) else {"command": record}
    figures = write_figures(runs, out_dir)
    lines = [f"# {title}", "", f"Made by `{record.get('command', '?')}`.", "", "## What ran", ""]
    engines = [r.engine for r in runs.values()]
    lines += [f"- **{s['title']}**: {s['samples']} samples, {s['duration_s']:g} s of sim time, engine {engine}, "
              f"from `{s['source']}`" for s, engine in zip(summaries, engines)]
    events = events_markdown(runs)
    if events:
        lines += ["", "Changes while running (from the recorded /parameter_events; marked on every time axis):", "",
                  *events]
    lines += ["", "## Table 2: MSE per joint (rad^2), ours / paper", "", table2_markdown(summaries), "",
              "Only runs of the paper's scenario (law, gains, fault, uncertainty, duration, Ts, no change while "
              "running) are set against the printed values. Our arm's inertias are an assumption (Table 1 gives "
              "none) and some of the paper's values are missing, so even those differ from the printed ones "
              "(docs/reproduction.md).", ""]
    if any("peak_abs_error_after_onset" in s for s in summaries):
        lines += ["## Errors around the fault (rad, joints 1-3)", "", metrics_markdown(summaries), ""]
    lines += ["## Provenance", "", *provenance.markdown(record), ""]
    for key, run in runs.items():
        bag_record = getattr(run, "provenance", None)
        if bag_record and bag_record.get("command") != record.get("command"):
            lines += [f"Recorded in `{key}` ({run.source}):", "", *provenance.markdown(bag_record), ""]
    lines += ["## Figures", ""]
    for path in figures:
        others = ", ".join(f"[{ext}]({path.with_suffix('.' + ext).name})" for ext in ("pdf", "svg"))
        lines += [f"### {CAPTIONS[path.name[:4]]}", "", f"![{path.stem}]({path.name})", "", f"Also as {others}.", ""]
    report = out_dir / "report.md"
    report.write_text("\n".join(lines))
    return report

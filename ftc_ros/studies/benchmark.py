"""The FTC benchmark: a versioned suite of scenarios, every law on the same seeded draws, metrics per
run and per cell with bootstrap intervals, and one ranking (``ftc-ros benchmark``).

A suite is a directory of scenario files (``benchmark/suite-v2/`` in the package). Each is YAML::

    name: encoder_noise_1e-3
    description: the paper's fault with 1e-3 rad of encoder noise on every joint
    robot: ur5                      # optional: a robot by name, with its parameter file
    score_exclude: [joint2]         # optional: joints not scored (a locked joint)
    study: {seed: 11, set: {...}, random: {...}}   # a study (docs/studies.md) without laws and runs

Every law meets draw k of a scenario with the same values (the study's common random numbers:
seeded by the scenario's seed and k). Per run (:func:`run_metrics`): Table 2's MSE summed over the
scored joints, the peak error after the onset, the settling time to 1e-3 rad after the onset, the
RMS torque, the torque's total variation per second (chatter), the time saturated, the detection
delay and whether the detector named the faulty joint, and divergence (the run's verdict). Per
cell (law x scenario, :func:`cell`): over the runs that did not diverge, the mean with a 95 %
bootstrap interval (2000 resamples, seeded) and the median; the diverged share is a metric of its
own, never a number in the mean. The ranking (:func:`ranking`): per scenario the laws by mean MSE
(a law that diverged in every run last), marked where the next law's interval overlaps; overall,
the mean of the per-scenario ranks. A run the law cannot even be configured for (no gains for
that robot in its parameter file) is *refused*: counted apart, neither diverged nor in the mean;
a law refused in every run of a scenario ranks last there.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..arm.resources import robot_params_file, robot_urdf, share_dir
from ..laws import LAW_TITLES
from ..params.files import load_params_file
from ..run.executor import execute
from ..run.scenario import Scenario
from ..wire import jsonio, yamlio
from .runner import Progress, batches, read_table, write_table
from .study import Refused, Study, parse_study, run_id, simulate_configurations

SUITE = "suite-v2"
SETTLE_RAD = 1e-3
BOOTSTRAP = 2000
METRICS = ("mse", "peak_after", "settling_s", "rms_torque", "tv_per_s", "saturated_s", "detect_delay_s")


class BenchmarkError(ValueError):
    """A suite or scenario file that cannot run, with the reason."""


@dataclass
class BenchScenario:
    """One scenario of a suite: its study (draws), base parameters and the joints it scores."""

    name: str
    description: str
    study: Study
    base: dict[str, Any]
    scored: list[str]


def default_suite() -> Path:
    """The packaged suite (``share/ftc_ros/benchmark/suite-v2``; suite-v1, the first 11 scenarios, stays beside it)."""
    return share_dir() / "benchmark" / SUITE


def load_scenario(path: Path, draws: int, duration: float | None, engine: str | None = None) -> BenchScenario:
    """A scenario file with ``draws`` runs per law (``duration`` and ``engine``, the plant's forward
    dynamics, override the file's)."""
    try:
        doc = yamlio.read_file(path, "benchmark scenario")
    except (OSError, yamlio.YamlError) as exc:
        raise BenchmarkError(f"{path}: {exc}") from None
    unknown = set(doc or {}) - {"name", "description", "robot", "score_exclude", "study"}
    if not isinstance(doc, dict) or "name" not in doc or "study" not in doc or unknown:
        raise BenchmarkError(f"{path}: a scenario has name, description, study (and robot, score_exclude); "
                             f"unknown: {sorted(unknown)}")
    study_doc = {**doc["study"], "runs": draws}
    if duration is not None:
        study_doc["duration"] = duration
    try:
        study = parse_study(study_doc)
    except ValueError as exc:
        raise BenchmarkError(f"{path}: {exc}") from None
    robot = doc.get("robot")
    base = load_params_file(robot_params_file(robot) if robot else None)
    if robot:
        robot_urdf(robot)
        base["robot_description_file"] = str(robot)
    base.update(study.settings)
    if engine:
        base["engine"] = engine
    names = Scenario.from_params({**base, "control_law": "ftsmc"}).model.joint_names
    excluded = list(doc.get("score_exclude") or [])
    if any(j not in names for j in excluded):
        raise BenchmarkError(f"{path}: score_exclude {excluded} names joints the robot does not have ({names})")
    return BenchScenario(str(doc["name"]), str(doc.get("description", "")), study, base,
                         [j for j in names if j not in excluded])


def load_suite(directory: Path, draws: int, duration: float | None, engine: str | None = None) -> list[BenchScenario]:
    """Every ``*.yaml`` of ``directory``, in name order (:func:`load_scenario`)."""
    files = sorted(Path(directory).glob("*.yaml"))
    if not files:
        raise BenchmarkError(f"no scenario files (*.yaml) in {directory}")
    return [load_scenario(f, draws, duration, engine) for f in files]


def run_metrics(base: dict[str, Any], config: dict[str, Any], scored: list[str], scenario: str = "") -> dict[str, Any]:
    """One run's metrics (the module docstring), a row of the tidy table (``p.<name>``: the drawn
    values); a refused or failed run is ``diverged``."""
    return batch_metrics(base, [config], scored, scenario)[0]


def batch_metrics(base: dict[str, Any], configs: list[dict[str, Any]], scored: list[str],
                  scenario: str = "") -> list[dict[str, Any]]:
    """:func:`run_metrics` of several draws of one scenario, simulated in batches where they can be
    (each row equals its single run)."""
    results = simulate_configurations(base, configs)
    return [_metrics(base, config, result, scored, scenario) for config, result in zip(configs, results)]


def _metrics(base, config, result, scored: list[str], scenario: str) -> dict[str, Any]:
    row = {"id": run_id(config, base), "scenario": scenario, "law": config["law"], "k": config["k"],
           **{f"p.{k}": (jsonio.dumps(v) if isinstance(v, list) else v) for k, v in config["values"].items()},
           "error": ""}
    if isinstance(result, Refused):   # the law cannot be configured for this scenario (no gains for this robot)
        return {**row, "refused": True, "diverged": False, "error": str(result)[:200]}
    if isinstance(result, Exception):   # the numerics gave out
        return {**row, "refused": False, "diverged": True, "error": str(result)[:200]}
    idx = [result.joint_names.index(j) for j in scored]
    e, t = result.e[:, idx], result.t
    onset = result.fault_onset
    after = t >= onset if onset is not None else np.zeros(t.size, bool)
    worst = np.max(np.abs(e), axis=1)
    settling = None
    if after.any():
        outside = np.nonzero(after & (worst >= SETTLE_RAD))[0]
        settling = 0.0 if outside.size == 0 else (float(t[outside[-1]] - onset) if outside[-1] < t.size - 1 else None)
    tau = result.tau_cmd
    duration = float(t[-1] - t[0]) if t.size > 1 else 0.0
    first = result.detections[0] if result.detections else None
    fault_joint = result.params.get("fault.joint")
    verdict = result.verdict()
    return {**row, "refused": False, "diverged": bool(verdict["diverged"]),
            "mse": float(np.mean(e**2, axis=0).sum()),
            "peak_after": float(worst[after].max()) if after.any() else None,
            "settling_s": settling,
            "rms_torque": float(np.sqrt(np.mean(tau**2))),
            "tv_per_s": float(np.abs(np.diff(tau, axis=0)).sum() / duration) if duration > 0 else None,
            "saturated_s": float(result.run.get("saturated_time_s", 0.0)),
            "detect_delay_s": (first["t"] - onset) if first and onset is not None else None,
            "isolated": bool(first and fault_joint is not None and str(first["joint"]) == str(fault_joint))}


def bootstrap_ci(values: np.ndarray, seed: int = 0) -> tuple[float, float]:
    """The 95 % percentile interval of the mean over ``BOOTSTRAP`` resamples (seeded)."""
    if values.size < 2:
        return float(values.mean()), float(values.mean())
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, values.size, (BOOTSTRAP, values.size))].mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def cell(rows: list[dict[str, Any]], seed: int = 0) -> dict[str, Any]:
    """A law x scenario cell: per metric the mean, 95 % interval and median over the runs that did not
    diverge, and the diverged share."""
    refused = [r for r in rows if r.get("refused") is True]
    ran = [r for r in rows if r.get("refused") is not True]
    kept = [r for r in ran if not r.get("diverged")]
    out: dict[str, Any] = {"n": len(ran), "refused": len(refused),
                           "diverged_rate": 1.0 - len(kept) / len(ran) if ran else None}
    for name in METRICS:
        values = np.array([r[name] for r in kept if isinstance(r.get(name), (int, float)) and math.isfinite(r[name])],
                          float)
        if values.size == 0:
            out[name] = {"mean": None, "ci95": [None, None], "median": None, "n": 0}
            continue
        lo, hi = bootstrap_ci(values, seed)
        out[name] = {"mean": float(values.mean()), "ci95": [lo, hi], "median": float(np.median(values)),
                     "n": int(values.size)}
    return out


def ranking(cells: list[dict[str, Any]]) -> dict[str, Any]:
    """Per scenario the laws by mean MSE (diverged in every run: last), each marked ``overlaps_next``
    when the next law's 95 % interval overlaps its own; overall the mean of the per-scenario ranks."""
    per: dict[str, list] = {}
    for scenario in dict.fromkeys(c["scenario"] for c in cells):
        mine = [c for c in cells if c["scenario"] == scenario]
        mine.sort(key=lambda c: (c["metrics"]["mse"]["mean"] is None, c["metrics"]["mse"]["mean"] or 0.0))
        order = []
        for i, c in enumerate(mine):
            nxt = mine[i + 1]["metrics"]["mse"]["ci95"] if i + 1 < len(mine) else [None, None]
            own = c["metrics"]["mse"]["ci95"]
            overlap = None not in (own[1], nxt[0]) and nxt[0] <= own[1]
            order.append({"law": c["law"], "rank": i + 1, "mse": c["metrics"]["mse"]["mean"],
                          "overlaps_next": bool(overlap)})
        per[scenario] = order
    laws = dict.fromkeys(c["law"] for c in cells)
    overall = sorted(({"law": law, "mean_rank": float(np.mean([next(o["rank"] for o in order if o["law"] == law)
                                                                for order in per.values()]))} for law in laws),
                     key=lambda r: r["mean_rank"])
    return {"per_scenario": per, "overall": overall}


def run_benchmark(suite: list[BenchScenario], laws: list[str], jobs: int = 0, client=None,
                  table: Path | None = None, suite_name: str = SUITE) -> dict[str, Any]:
    """Every law on every scenario's draws; the contract's JSON: ``{"suite", "cells", "ranking"}``
    (and ``runs``, the rows). With ``table`` (CSV or Parquet) the runs already there are not run again
    (resume: a row's id digests its scenario's settings, law and drawn values), and what finishes is
    written as it comes."""
    ids, todo, count = [], [], 0
    have = {r["id"]: r for r in (read_table(table) if table is not None else [])}
    for s in suite:
        s.study.laws = list(laws)
        configs = s.study.configurations()
        ids += [run_id(c, s.base) for c in configs]
        missing = [c for c in configs if run_id(c, s.base) not in have]
        count += len(missing)
        todo += [(s.base, chunk, s.scored, s.name) for chunk in batches(missing, jobs)]
    rows = [r for r in have.values()]
    if count < len(ids):
        print(f"resuming: {len(ids) - count} of {len(ids)} runs already in {table}", file=sys.stderr)
    progress = Progress(count, "benchmark")
    try:
        for _, done in execute(batch_metrics, todo, jobs, client):
            for row in done:
                rows.append(row)
                progress.step()
            if table is not None:
                write_table(table, rows)
    finally:
        progress.close()
        if table is not None:
            write_table(table, rows)
    wanted = set(ids)
    rows = [r for r in rows if r["id"] in wanted]   # the table may hold other laws or more draws
    cells = []
    for s in suite:
        for law in laws:
            mine = [r for r in rows if r["scenario"] == s.name and r["law"] == law]
            cells.append({"law": law, "scenario": s.name, "n": len(mine), "metrics": cell(mine)})
    return {"suite": suite_name, "scenarios": [{"name": s.name, "description": s.description, "scored": s.scored}
                                               for s in suite],
            "cells": cells, "ranking": ranking(cells), "runs": rows}


def plot_benchmark(result: dict[str, Any], out: Path) -> list[Path]:
    """``ranks.png``: a heat map of each law's rank per scenario (values written in); ``mse.png``: box
    plots of the MSE per scenario and law (log scale, display names)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenarios = [s["name"] for s in result["scenarios"]]
    laws = [r["law"] for r in result["ranking"]["overall"]]
    names = [LAW_TITLES.get(law, law) for law in laws]
    ranks = np.array([[next(o["rank"] for o in result["ranking"]["per_scenario"][s] if o["law"] == law)
                       for s in scenarios] for law in laws], float)
    fig, ax = plt.subplots(figsize=(1.0 + 0.9 * len(scenarios), 1.0 + 0.45 * len(laws)))
    im = ax.imshow(ranks, cmap="viridis_r", aspect="auto")
    for i in range(len(laws)):
        for j in range(len(scenarios)):   # viridis_r is light at low ranks: dark text there
            light = im.norm(ranks[i, j]) < 0.4
            ax.text(j, i, f"{ranks[i, j]:.0f}", ha="center", va="center", color="black" if light else "white",
                    fontsize=9)
    ax.set_xticks(range(len(scenarios)), scenarios, rotation=40, ha="right")
    ax.set_yticks(range(len(laws)), names)
    ax.set_title(f"{result['suite']}: rank by mean MSE (1 = best)")
    fig.colorbar(im, ax=ax, label="rank")
    fig.tight_layout()
    paths = [out / "ranks.png"]
    fig.savefig(paths[0], dpi=150)
    plt.close(fig)
    cols = min(4, len(scenarios))
    rows_n = -(-len(scenarios) // cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(4.2 * cols, 3.2 * rows_n), squeeze=False)
    for ax, s in zip(axes.flat, scenarios):
        data = [[r["mse"] for r in result["runs"] if r["scenario"] == s and r["law"] == law
                 and not r.get("diverged") and isinstance(r.get("mse"), float) and r["mse"] > 0] for law in laws]
        ax.boxplot([d if d else [np.nan] for d in data])
        ax.set_yscale("log")
        ax.set_xticks(range(1, len(laws) + 1), names, rotation=60, ha="right", fontsize=7)
        ax.set_title(s, fontsize=9)
        ax.set_ylabel("MSE [rad²]", fontsize=8)
    for ax in list(axes.flat)[len(scenarios):]:
        ax.axis("off")
    fig.tight_layout()
    paths.append(out / "mse.png")
    fig.savefig(paths[1], dpi=150)
    plt.close(fig)
    return paths


def _fmt(stat: dict) -> str:
    if stat["mean"] is None:
        return "n/a"
    lo, hi = stat["ci95"]
    return f"{stat['mean']:.3g} [{lo:.3g}, {hi:.3g}]"


def leaderboard_markdown(result: dict[str, Any], command: str) -> str:
    """The leaderboard: the overall ranking, then per scenario the laws in order with MSE (mean and
    95 % interval), peak error after the onset, settling time, RMS torque, chatter and divergence."""
    lines = [f"# FTC benchmark, {result['suite']}", "", f"Made by `{command}`.", "",
             "## Overall (mean of the per-scenario ranks by MSE)", "", "| rank | law | mean rank |",
             "| --- | --- | --- |"]
    for i, r in enumerate(result["ranking"]["overall"], 1):
        lines.append(f"| {i} | `{r['law']}` | {r['mean_rank']:.2f} |")
    by = {(c["scenario"], c["law"]): c for c in result["cells"]}
    for s in result["scenarios"]:
        lines += ["", f"## {s['name']}", "", s["description"], "",
                  "| rank | law | MSE [rad²] mean [95 % CI] | median MSE | peak \\|e\\| after onset [rad] | "
                  "settling to 1e-3 rad [s] | RMS torque [Nm] | TV/s [Nm/s] | diverged |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for o in result["ranking"]["per_scenario"][s["name"]]:
            m = by[(s["name"], o["law"])]["metrics"]
            mark = " ~" if o["overlaps_next"] else ""
            med = "n/a" if m["mse"]["median"] is None else f"{m['mse']['median']:.3g}"
            div = "n/a" if m["diverged_rate"] is None else f"{m['diverged_rate']:.0%}"
            if m.get("refused"):
                div += f" ({m['refused']} refused: not configurable)"
            lines.append(f"| {o['rank']}{mark} | `{o['law']}` | {_fmt(m['mse'])} | {med} | {_fmt(m['peak_after'])} | "
                         f"{_fmt(m['settling_s'])} | {_fmt(m['rms_torque'])} | {_fmt(m['tv_per_s'])} | {div} |")
    lines += ["", "`~`: the next law's 95 % interval of the MSE overlaps this one's (the order between them is not "
              "resolved by these draws). Means and intervals are over the runs that did not diverge."]
    return "\n".join(lines) + "\n"


def write_outputs(result: dict[str, Any], out: Path, command: str, plots: bool = True) -> None:
    """``leaderboard.md``, ``benchmark.json`` and (with ``plots``) ``ranks.png`` and ``mse.png`` in
    ``out``; the tidy table ``runs.csv`` is written as the runs finish (:func:`run_benchmark`)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "leaderboard.md").write_text(leaderboard_markdown(result, command))
    (out / "benchmark.json").write_text(jsonio.dumps({k: v for k, v in result.items() if k != "runs"}))
    if plots:
        plot_benchmark(result, out)


"""The FTC benchmark: a versioned suite of scenarios, every law on the same seeded draws, metrics per
run and per cell, paired statistics and an absolute score (``ftc-ros benchmark``).

A suite is a directory of scenario files (``benchmark/suite-v3/`` in the package), and from v3 on a
frozen protocol (``protocol.yaml``, :mod:`ftc_ros.studies.protocol`). Each scenario is YAML::

    name: encoder_noise_1e-3
    description: the paper's fault with 1e-3 rad of encoder noise on every joint
    robot: ur5                      # optional: a robot by name, with its parameter file
    score_exclude: [joint2]         # optional: joints not scored (a locked joint)
    study: {seed: 11, set: {...}, random: {...}}   # a study (docs/studies.md) without laws and runs

Every law meets draw k of a scenario with the same values (the study's common random numbers:
seeded by the scenario's seed and k). Per run (:func:`run_metrics`): Table 2's MSE summed over the
scored joints, the peak error after the onset, the settling time to 1e-3 rad after the onset (None:
never settled, censored), the RMS torque, chatter (the torque's total variation per second and the
share of sign changes of its increment), the time and size over the real actuators' limits, the
time saturated, the detection delay, false alarms and isolation, the run's own verdict
(``diverged``: the safety brake or the numerics) and ``failed``, the protocol's task-level criterion.

Per cell (law x scenario, :func:`cell`): ``n`` = the draws; the failures with a Wilson interval; each
metric's mean (95 % bootstrap interval) and median over the runs that did not fail, labelled so.
The ranking (:func:`ranking`) is paired: per draw the laws are ranked by MSE, a failed run below every
run of its draw that did not fail, ties at mid-ranks; per scenario the mean of those ranks and a
Wilcoxon signed-rank test between every pair with Holm's correction (``indistinguishable`` where it
says so); overall Friedman's test over the scenarios with Nemenyi's critical difference, over the
base laws (a variant, ``base_law``, is shown in its base law's group, not as a rank of its own).
The score (:mod:`ftc_ros.studies.score`) is absolute per law: ratios to the protocol's reference law.
A run the law cannot even be configured for (no gains for that robot) is *refused*: counted apart.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..arm.resources import robot_params_file, robot_urdf, share_dir
from ..laws import LAWS
from ..params.files import load_params_file
from ..results.provenance import git_commit, package_version
from ..run.executor import execute
from ..run.scenario import Scenario
from ..wire import jsonio, yamlio
from .gainsets import (
    PRINTED,
    TUNED,
    entry_name,
    entry_title,
    parse_entry,
    robot_key,
    tuned_file,
    tuned_gains,
    tuned_sets,
)
from .protocol import Failure, Protocol, effective_gains, gains_digest, load_protocol
from .runner import Progress, batches, read_table, write_table
from .score import overall_scores
from .stats import draw_ranks, friedman, midranks, outcome_matrix, pairwise, wilson
from .study import Refused, Study, parse_study, run_id, simulate_configurations

SUITE = "suite-v3"
SETTLE_RAD = 1e-3
BOOTSTRAP = 2000
METRICS = ("mse", "peak_after", "settling_s", "rms_torque", "tv_per_s", "chatter", "over_limit_s", "over_limit_nm",
           "saturated_s", "detect_delay_s", "false_alarms")


class BenchmarkError(ValueError):
    """A suite or scenario file that cannot run, with the reason."""


@dataclass
class BenchScenario:
    """One scenario of a suite: its study (draws), base parameters, the joints it scores; under a
    protocol (suite-v3 on), the protocol, the digest of the scenario's file and the actuators' limits."""

    name: str
    description: str
    study: Study
    base: dict[str, Any]
    scored: list[str]
    joint_names: list[str]
    protocol: Protocol | None = None
    digest: str = ""
    limits: list[float] | None = None
    robot: str = ""
    directory: Path | None = None

    def run_id(self, config: dict[str, Any], base: dict[str, Any] | None = None) -> str:
        """A run's id: v1 and v2 as they ran (:func:`run_id`); under a protocol, :meth:`Protocol.run_id` (over
        ``base``, the scenario's parameters with an entry's tuned gains, where given)."""
        if self.protocol is None:
            return run_id(config, self.base)
        gains = effective_gains(config["law"], {**(base or self.base), **config["values"]}, len(self.joint_names))
        return self.protocol.run_id(self.digest, config["law"], config["k"], config["values"], gains)

    def refused_id(self, config: dict[str, Any], why: Refused) -> str:
        """The id of a run refused before it could be configured (a tuned entry without its set)."""
        gains = {"refused": str(why), "gains": config.get("gains", PRINTED)}
        if self.protocol is None:
            return hashlib.sha256(json.dumps([run_id(config, self.base), gains]).encode()).hexdigest()[:16]
        return self.protocol.run_id(self.digest, config["law"], config["k"], config["values"], gains)

    def entry_base(self, law: str, gains: str) -> dict[str, Any] | Refused:
        """The parameters ``law`` runs with at ``gains``: the scenario's, with the suite's tuned set over them
        (:mod:`ftc_ros.studies.gainsets`); a tuned entry without a set for this robot is refused."""
        if gains == PRINTED:
            return self.base
        tuned = tuned_gains(self.directory, self.robot, law) if self.directory is not None else None
        if tuned is None:
            return Refused(f"no tuned gains of {law} for {robot_key(self.robot)} in this suite "
                           f"({tuned_file(self.directory or Path('.'), self.robot, law)})")
        return {**self.base, **tuned}


def default_suite() -> Path:
    """The packaged suite (``share/ftc_ros/benchmark/suite-v3``; v1 and v2 stay beside it as they ran)."""
    return share_dir() / "benchmark" / SUITE


def default_failure() -> Failure:
    """The failure criterion of a suite without a protocol (v1, v2): the packaged suite-v3's."""
    protocol = load_protocol(default_suite())
    assert protocol is not None, "the packaged suite-v3 has its protocol.yaml"
    return protocol.failure


def load_scenario(path: Path, draws: int, duration: float | None, engine: str | None = None,
                  protocol: Protocol | None = None) -> BenchScenario:
    """A scenario file with ``draws`` runs per law (``duration`` and ``engine``, the plant's forward
    dynamics, override the file's; under a ``protocol`` they may not: it pins them)."""
    try:
        text = path.read_text()
        doc = yamlio.read_file(path, "benchmark scenario")
    except (OSError, yamlio.YamlError) as exc:
        raise BenchmarkError(f"{path}: {exc}") from None
    unknown = set(doc or {}) - {"name", "description", "robot", "score_exclude", "study"}
    if not isinstance(doc, dict) or "name" not in doc or "study" not in doc or unknown:
        raise BenchmarkError(f"{path}: a scenario has name, description, study (and robot, score_exclude); "
                             f"unknown: {sorted(unknown)}")
    study_doc = {**doc["study"], "runs": draws}
    if protocol is not None:
        study_doc["duration"] = protocol.plant["duration"]
    elif duration is not None:
        study_doc["duration"] = duration
    try:
        study = parse_study(study_doc)
    except ValueError as exc:
        raise BenchmarkError(f"{path}: {exc}") from None
    robot = str(doc.get("robot") or "")
    base = load_params_file(robot_params_file(robot) if robot else None)
    if robot:
        robot_urdf(robot)
        base["robot_description_file"] = robot
    base.update(study.settings)
    limits = None
    if protocol is not None:
        protocol.check_robot(robot)
        base.update(protocol.settings())
        limits = protocol.limits.get(robot)
    elif engine:
        base["engine"] = engine
    names = Scenario.from_params({**base, "control_law": "ftsmc"}).model.joint_names
    excluded = list(doc.get("score_exclude") or [])
    if any(j not in names for j in excluded):
        raise BenchmarkError(f"{path}: score_exclude {excluded} names joints the robot does not have ({names})")
    return BenchScenario(str(doc["name"]), str(doc.get("description", "")), study, base,
                         [j for j in names if j not in excluded], names, protocol,
                         hashlib.sha256(text.encode()).hexdigest()[:16], limits, robot, path.parent)


def _training_protocol(directory: Path) -> Protocol | None:
    """A training set's protocol: its suite's (``<suite>/training`` or ``<suite>/training/<robot>``)."""
    for up in (directory, directory.parent):
        if up.name == "training":
            return load_protocol(up.parent)
    return None


def load_suite(directory: Path, draws: int | None, duration: float | None,
               engine: str | None = None) -> list[BenchScenario]:
    """Every ``*.yaml`` of ``directory`` but the protocol, in name order (:func:`load_scenario`);
    ``draws`` None: the protocol's (10 without one)."""
    protocol = load_protocol(Path(directory)) or _training_protocol(Path(directory))
    if protocol is not None and (duration is not None or engine):
        raise BenchmarkError(f"{directory}: its protocol pins the duration and the engine (--duration, --engine "
                             "are for suites without one)")
    files = sorted(f for f in Path(directory).glob("*.yaml") if f.name != "protocol.yaml")
    if not files:
        raise BenchmarkError(f"no scenario files (*.yaml) in {directory}")
    draws = draws or (protocol.draws if protocol else 10)
    return [load_scenario(f, draws, duration, engine, protocol) for f in files]


def run_metrics(base: dict[str, Any], config: dict[str, Any], scored: list[str], scenario: str = "",
                context: dict[str, Any] | None = None) -> dict[str, Any]:
    """One run's metrics (the module docstring), a row of the tidy table (``p.<name>``: the drawn
    values); a refused or failed run is ``diverged``."""
    return batch_metrics(base, [config], scored, scenario, context)[0]


def batch_metrics(base: dict[str, Any], configs: list[dict[str, Any]], scored: list[str],
                  scenario: str = "", context: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """:func:`run_metrics` of several draws of one scenario, simulated in batches where they can be
    (each row equals its single run). ``context``: the run ids, the failure criterion, the limits and
    what the rows record of the protocol (:func:`_context`)."""
    context = context or {}
    results = simulate_configurations(base, configs)
    return [_metrics(base, config, result, scored, scenario, context) for config, result in zip(configs, results)]


def _row_head(base, config, scenario: str, context: dict[str, Any]) -> dict[str, Any]:
    ids = context.get("ids", {})
    gains = config.get("gains", PRINTED)
    head = {"id": ids.get(config["k"], run_id(config, base)), "scenario": scenario,
            "law": entry_name(config["law"], gains),
            "k": config["k"], **{f"p.{k}": (jsonio.dumps(v) if isinstance(v, list) else v)
                                 for k, v in config["values"].items()}, "error": ""}
    if context.get("protocol"):
        head.update(context["protocol"])
        head["gains_digest"] = context.get("gains", {}).get(config["k"], "")
        head["gains"] = gains
    return head


def _metrics(base, config, result, scored: list[str], scenario: str, context: dict[str, Any]) -> dict[str, Any]:
    row = _row_head(base, config, scenario, context)
    if isinstance(result, Refused):   # the law cannot be configured for this scenario (no gains for this robot)
        return {**row, "refused": True, "diverged": False, "failed": False, "error": str(result)[:200]}
    if isinstance(result, Exception):   # the numerics gave out
        return {**row, "refused": False, "diverged": True, "failed": True, "failed_reason": "the numerics gave out",
                "error": str(result)[:200]}
    idx = [result.joint_names.index(j) for j in scored]
    e, t = result.e[:, idx], result.t
    onset = result.fault_onset
    after = t >= onset if onset is not None else np.zeros(t.size, bool)
    worst = np.max(np.abs(e), axis=1)
    tau = result.tau_cmd
    duration = float(t[-1] - t[0]) if t.size > 1 else 0.0
    verdict = result.verdict()
    failure = context.get("failure") or default_failure()
    failed, why = failure.failed(t, e, braked=bool(verdict["diverged"]))
    return {**row, "refused": False, "diverged": bool(verdict["diverged"]), "failed": failed, "failed_reason": why,
            "mse": float(np.mean(e**2, axis=0).sum()),
            "peak_after": float(worst[after].max()) if after.any() else None,
            "settling_s": _settling(t, worst, after, onset),
            "rms_torque": float(np.sqrt(np.mean(tau**2))),
            "tv_per_s": float(np.abs(np.diff(tau, axis=0)).sum() / duration) if duration > 0 else None,
            "chatter": _sign_change_share(tau),
            **_over_limits(t, tau, context.get("limits")),
            "saturated_s": float(result.run.get("saturated_time_s", 0.0)),
            **_detection(result, onset)}


def _settling(t: np.ndarray, worst: np.ndarray, after: np.ndarray, onset: float | None) -> float | None:
    """Seconds from the onset to the last sample outside SETTLE_RAD (0: never outside; None: still outside
    at the end, i.e. never settled: censored, not missing)."""
    if not after.any():
        return None
    outside = np.nonzero(after & (worst >= SETTLE_RAD))[0]
    if outside.size == 0:
        return 0.0
    return float(t[outside[-1]] - onset) if outside[-1] < t.size - 1 else None


def _sign_change_share(tau: np.ndarray) -> float | None:
    """The share of samples where the torque's increment changes sign (on any joint, averaged over joints):
    about 1 for a period-2 limit cycle, small for a smooth torque."""
    d = np.diff(tau, axis=0)
    if d.shape[0] < 2:
        return None
    flips = (d[1:] * d[:-1]) < 0
    return float(np.mean(flips))


def _over_limits(t: np.ndarray, tau: np.ndarray, limits: list[float] | None) -> dict[str, float | None]:
    """Time any joint's commanded torque is beyond the real actuators' limit, and the largest excess (Nm)."""
    if not limits:
        return {"over_limit_s": None, "over_limit_nm": None}
    excess = np.abs(tau) - np.asarray(limits, float)
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    return {"over_limit_s": float(np.any(excess > 0, axis=1).sum() * dt),
            "over_limit_nm": float(max(0.0, excess.max()))}


def _detection(result, onset: float | None) -> dict[str, Any]:
    """The detector's delay after the onset, its alarms before it, and whether it named the faulty joint."""
    found = list(result.detections or [])
    early = [d for d in found if onset is None or d["t"] < onset]
    first = next((d for d in found if onset is not None and d["t"] >= onset), None)
    fault_joint = result.params.get("fault.joint")
    return {"detect_delay_s": (first["t"] - onset) if first else None, "false_alarms": len(early),
            "isolated": bool(first and fault_joint is not None and str(first["joint"]) == str(fault_joint))}


def bootstrap_ci(values: np.ndarray, seed: int = 0) -> tuple[float, float]:
    """The 95 % percentile interval of the mean over ``BOOTSTRAP`` resamples (seeded)."""
    if values.size < 2:
        return float(values.mean()), float(values.mean())
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, values.size, (BOOTSTRAP, values.size))].mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def _failed(r: dict[str, Any]) -> bool:
    """A row's failure: its ``failed`` (rows of older tables: its divergence)."""
    value = r.get("failed")
    return bool(r.get("diverged")) if value is None or value == "" else value in (True, "True", "true", 1)


def cell(rows: list[dict[str, Any]], seed: int = 0) -> dict[str, Any]:
    """A law x scenario cell: ``n`` (every draw), the refused, the failures (count, rate, Wilson 95 %
    interval), the diverged share, and per metric the mean, 95 % interval and median over the runs that
    did not fail (``"over": "survivors"``); settling counts the runs that never settled apart."""
    refused = [r for r in rows if r.get("refused") is True]
    ran = [r for r in rows if r.get("refused") is not True]
    fails = [r for r in ran if _failed(r)]
    kept = [r for r in ran if not _failed(r)]
    lo, hi = wilson(len(fails), len(ran))
    out: dict[str, Any] = {"n": len(rows), "refused": len(refused),
                           "failures": {"count": len(fails), "rate": len(fails) / len(ran) if ran else None,
                                        "ci95": [lo, hi]},
                           "diverged_rate": sum(bool(r.get("diverged")) for r in ran) / len(ran) if ran else None,
                           "not_settled": sum(r.get("settling_s") is None and r.get("peak_after") is not None
                                              for r in kept)}
    for name in METRICS:
        values = np.array([r[name] for r in kept if isinstance(r.get(name), (int, float)) and math.isfinite(r[name])],
                          float)
        if values.size == 0:
            out[name] = {"mean": None, "ci95": [None, None], "median": None, "n": 0, "over": "survivors"}
            continue
        lo, hi = bootstrap_ci(values, seed)
        out[name] = {"mean": float(values.mean()), "ci95": [lo, hi], "median": float(np.median(values)),
                     "n": int(values.size), "over": "survivors"}
    return out


def base_law(law: str) -> str:
    """The entry a variant's entry modifies (itself for a law that is none), at the same gains."""
    name, gains = parse_entry(law)
    cls = LAWS.get(name)
    return entry_name(getattr(cls, "base_law", None) or name, gains)


def _scenario_outcomes(rows: list[dict[str, Any]], scenario: str, laws: list[str]) -> tuple[list[str], np.ndarray]:
    """The draws every law ran (none refused), and their (draws, laws) MSE outcomes, failures +inf."""
    by = {(r["law"], int(r["k"])): r for r in rows if r["scenario"] == scenario and r.get("refused") is not True}
    draws = sorted({k for (_, k) in by})
    laws = [law for law in laws if any((law, k) in by for k in draws)]
    common = [k for k in draws if all((law, k) in by for law in laws)]
    values = {law: [by[(law, k)].get("mse") for k in common] for law in laws}
    failed = {law: [_failed(by[(law, k)]) for k in common] for law in laws}
    return laws, outcome_matrix(values, failed) if common and laws else np.zeros((0, len(laws)))


def ranking(rows: list[dict[str, Any]], scenarios: list[str], laws: list[str], alpha: float = 0.05) -> dict[str, Any]:
    """Paired ranks: per scenario the mean per-draw rank by MSE (failures last, ties at mid-ranks) and the
    Holm-corrected Wilcoxon tests between the entries (a law at printed and at tuned gains are two); overall
    Friedman's test over the scenarios with Nemenyi's critical difference, among the base laws (variants
    ranked in their base law's group) at one kind of gains: ``overall`` the printed, ``overall_tuned`` the
    tuned entries (where there are any)."""
    per = {}
    for scenario in scenarios:
        ran, outcomes = _scenario_outcomes(rows, scenario, laws)
        if outcomes.shape[0] == 0:
            per[scenario] = {"order": [], "pairs": [], "draws": 0}
            continue
        mean = draw_ranks(outcomes).mean(axis=0)
        order = sorted(range(len(ran)), key=lambda j: (mean[j], ran[j]))
        per[scenario] = {"draws": int(outcomes.shape[0]),
                         "order": [{"law": ran[j], "mean_draw_rank": float(mean[j]), "rank": i + 1,
                                    "base_law": base_law(ran[j])} for i, j in enumerate(order)],
                         "pairs": pairwise(outcomes, ran, alpha) if len(ran) > 1 else []}
    out: dict[str, Any] = {"per_scenario": per}
    for gains, key in ((PRINTED, "overall"), (TUNED, "overall_tuned")):
        bases = [law for law in laws if base_law(law) == law and parse_entry(law)[1] == gains]
        if bases or gains == PRINTED:
            out[key] = _overall(rows, scenarios, bases)
    return out


def _overall(rows: list[dict[str, Any]], scenarios: list[str], bases: list[str]) -> dict[str, Any]:
    """Friedman's test and Nemenyi's critical difference among ``bases`` over the scenarios all of them ran."""
    blocks = []
    for scenario in scenarios:
        base_ran, base_out = _scenario_outcomes(rows, scenario, bases)
        if base_ran == bases and base_out.shape[0]:
            blocks.append(midranks(draw_ranks(base_out).mean(axis=0)))   # the scenario's ranks of the laws
    overall: dict[str, Any] = {"laws": bases, "blocks": len(blocks)}
    if len(blocks) >= 2 and len(bases) >= 2:
        test = friedman(np.vstack(blocks))
        overall.update({"friedman": {"statistic": test["chi2"], "iman_davenport_f": test["iman_davenport_f"],
                                     "p": test["p"]},
                        "critical_difference": test["critical_difference"],
                        "mean_ranks": sorted(({"law": law, "mean_rank": r}
                                              for law, r in zip(bases, test["mean_ranks"])),
                                             key=lambda x: (x["mean_rank"], x["law"]))})
    return overall


def _context(s: BenchScenario, configs: list[dict[str, Any]], base: dict[str, Any] | None = None) -> dict[str, Any]:
    """What the rows of ``configs`` (run over ``base``, default the scenario's) need besides the run: their ids,
    the failure criterion and limits, and under a protocol its digest, the package version and commit (outside
    the digest) and the gains' digests."""
    base = base or s.base
    context: dict[str, Any] = {"ids": {c["k"]: s.run_id(c, base) for c in configs}, "limits": s.limits,
                               "failure": s.protocol.failure if s.protocol else None}
    if s.protocol is not None:
        context["protocol"] = {"protocol": s.protocol.digest, "suite": s.protocol.suite,
                               "package_version": package_version(), "commit": git_commit() or ""}
        context["gains"] = {c["k"]: gains_digest(effective_gains(c["law"], {**base, **c["values"]},
                                                                 len(s.joint_names))) for c in configs}
    return context


def run_benchmark(suite: list[BenchScenario], laws: list[str], jobs: int = 0, client=None,
                  table: Path | None = None, suite_name: str = SUITE) -> dict[str, Any]:
    """Every law on every scenario's draws; the contract's JSON: ``{"suite", "cells", "ranking"}``
    (and ``runs``, the rows). With ``table`` (CSV or Parquet) the runs already there are not run again
    (resume: a row's id digests its scenario's settings, law and drawn values; under a protocol, the
    protocol and the law's gains too), and what finishes is written as it comes."""
    ids, todo, count = [], [], 0   # ids: (entry, run id): a tuned set equal to the printed gains is the same run
    have = {_key(r): r for r in (read_results(table) if table is not None else [])}   # of two entries, a row each
    protocols = {s.protocol.digest for s in suite if s.protocol is not None}
    mixed = {r.get("protocol") for r in have.values() if r.get("protocol")} - protocols
    if mixed:
        raise BenchmarkError(f"{table}: rows of another protocol ({', '.join(sorted(mixed))}): results of two "
                             "protocols do not compare (use another --out)")
    refused: list[dict[str, Any]] = []   # tuned entries without a set for the scenario's robot: rows, no run
    cells: set[tuple[str, str, int]] = set()   # (scenario, entry, draw) of every run this call wants
    for s in suite:
        for gains in (PRINTED, TUNED):
            entries = [law for law, g in map(parse_entry, laws) if g == gains]
            for base, configs in _entry_configs(s, entries, gains):
                cells |= {(s.name, entry_name(c["law"], gains), int(c["k"])) for c in configs}
                if isinstance(base, Refused):
                    context = {**_context(s, configs), "ids": {c["k"]: s.refused_id(c, base) for c in configs}}
                    new = [r for r in (_metrics(s.base, c, base, s.scored, s.name, context) for c in configs)
                           if _key(r) not in have]
                    refused += new
                    ids += [(entry_name(c["law"], gains), context["ids"][c["k"]]) for c in configs]
                    continue
                mine = {id(c): (entry_name(c["law"], gains), s.run_id(c, base)) for c in configs}
                ids += list(mine.values())
                missing = [c for c in configs if mine[id(c)] not in have]
                count += len(missing)
                todo += [(base, chunk, s.scored, s.name, _context(s, chunk, base)) for chunk in batches(missing, jobs)]
    superseded = _drop_superseded(have, set(ids), cells)
    if superseded:
        print(f"replacing {superseded} rows of {table} made with other gains or code (or refused then)",
              file=sys.stderr)
    rows = [r for r in have.values()] + refused
    if count + len(refused) < len(ids):
        print(f"resuming: {len(ids) - count - len(refused)} of {len(ids)} runs already in {table}", file=sys.stderr)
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
    rows = [r for r in rows if _key(r) in wanted]   # the table may hold other laws or more draws
    result = leaderboard(rows, [{"name": s.name, "description": s.description, "scored": s.scored} for s in suite],
                         laws, suite_name, suite[0].protocol if suite else None)
    if suite and suite[0].directory is not None and any(parse_entry(law)[1] == TUNED for law in laws):
        result["tuned_sets"] = tuned_sets(suite[0].directory)
    return result


def read_results(path: Path) -> list[dict[str, Any]]:
    """A results file's rows, each row under a protocol with its ``gains`` (rows written before the column
    existed have it empty: their entry's name says which, ``LAW`` printed)."""
    rows = read_table(path)
    for r in rows:
        if r.get("protocol") and not r.get("gains"):
            r["gains"] = parse_entry(str(r["law"]))[1]
    return rows


def _key(row: dict[str, Any]) -> tuple[str, str]:
    """A results row's key: its entry and run id (``LAW@tuned`` at gains equal to ``LAW``'s runs the same run)."""
    return str(row["law"]), str(row["id"])


def _drop_superseded(have: dict[tuple[str, str], dict[str, Any]], ids: set[tuple[str, str]],
                     cells: set[tuple[str, str, int]]) -> int:
    """Out of a table's rows: a row of a draw this call runs under another id (a refusal whose tuned set
    exists now; a run of a tuned set, or of code defaults, changed since), so that the table never holds a
    draw twice; how many went."""
    gone = [key for key, r in have.items() if key not in ids and (r["scenario"], r["law"], int(r["k"])) in cells]
    for key in gone:
        del have[key]
    return len(gone)


def _refuse_a_draw_twice(rows: list[dict[str, Any]]) -> None:
    seen: dict[tuple[str, str, int], str] = {}
    for r in rows:
        key = (str(r["scenario"]), str(r["law"]), int(r["k"]))
        if seen.setdefault(key, str(r["id"])) != str(r["id"]):
            raise BenchmarkError(f"two runs of {key[1]} on {key[0]}, draw {key[2]} (ids {seen[key]} and {r['id']}: "
                                 "made with other gains or code): a results file holds one run per draw")


def _entry_configs(s: BenchScenario, laws: list[str], gains: str):
    """(base, configurations) of ``laws`` at ``gains`` on scenario ``s``: the printed laws together over the
    scenario's parameters; each tuned law over its own (or its refusal)."""
    def configs(names: list[str]) -> list[dict[str, Any]]:
        s.study.laws = list(names)
        return [{**c, "gains": gains} if gains != PRINTED else c for c in s.study.configurations()]
    if gains == PRINTED:
        return [(s.base, configs(laws))] if laws else []
    return [(s.entry_base(law, gains), configs([law])) for law in laws]


def leaderboard(rows: list[dict[str, Any]], scenarios: list[dict[str, Any]], laws: list[str], suite_name: str,
                protocol: Protocol | None = None) -> dict[str, Any]:
    """Cells, ranking and (under a protocol) scores from result rows: the run's and ``benchmark compare``'s. Two
    runs of one draw (an entry's gains or code changed between them) are refused: a cell's n is its draws."""
    _refuse_a_draw_twice(rows)
    cells = []
    for s in scenarios:
        for law in laws:
            mine = [r for r in rows if r["scenario"] == s["name"] and r["law"] == law]
            cells.append({"law": law, "base_law": base_law(law), "scenario": s["name"], "n": len(mine),
                          "metrics": cell(mine)})
    alpha = float((protocol.statistics if protocol else {}).get("alpha", 0.05))
    out = {"suite": suite_name, "scenarios": scenarios, "cells": cells,
           "ranking": ranking(rows, [s["name"] for s in scenarios], laws, alpha), "runs": rows}
    if protocol is not None:
        out["protocol"] = protocol.digest
        out["scores"] = overall_scores(rows, protocol.scoring)
    return out


def _per_scenario_ranks(result: dict[str, Any], laws: list[str], scenarios: list[str]) -> np.ndarray:
    """(laws, scenarios) ranks (NaN where a law did not run)."""
    out = np.full((len(laws), len(scenarios)), np.nan)
    for j, s in enumerate(scenarios):
        for o in result["ranking"]["per_scenario"][s]["order"]:
            if o["law"] in laws:
                out[laws.index(o["law"]), j] = o["rank"]
    return out


def plot_benchmark(result: dict[str, Any], out: Path) -> list[Path]:
    """``ranks.png``: each law's rank per scenario (by mean per-draw rank; values written in); ``mse.png``:
    box plots of the MSE per scenario and law over the runs that did not fail (log scale); ``cd.png``: the
    base laws' mean ranks over the scenarios with Nemenyi's critical difference (when there are enough)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenarios = [s["name"] for s in result["scenarios"]]
    laws = list(dict.fromkeys(c["law"] for c in result["cells"]))
    names = [entry_title(law) for law in laws]
    ranks = _per_scenario_ranks(result, laws, scenarios)
    fig, ax = plt.subplots(figsize=(1.0 + 0.9 * len(scenarios), 1.0 + 0.45 * len(laws)))
    im = ax.imshow(ranks, cmap="viridis_r", aspect="auto")
    for i in range(len(laws)):
        for j in range(len(scenarios)):   # viridis_r is light at low ranks: dark text there
            if np.isfinite(ranks[i, j]):
                light = im.norm(ranks[i, j]) < 0.4
                ax.text(j, i, f"{ranks[i, j]:.0f}", ha="center", va="center", color="black" if light else "white",
                        fontsize=9)
    ax.set_xticks(range(len(scenarios)), scenarios, rotation=40, ha="right")
    ax.set_yticks(range(len(laws)), names)
    ax.set_title(f"{result['suite']}: rank by mean per-draw rank of the MSE, failures last (1 = best)")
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
                 and not _failed(r) and isinstance(r.get("mse"), float) and r["mse"] > 0] for law in laws]
        ax.boxplot([d if d else [np.nan] for d in data])
        ax.set_yscale("log")
        ax.set_xticks(range(1, len(laws) + 1), names, rotation=60, ha="right", fontsize=7)
        ax.set_title(s, fontsize=9)
        ax.set_ylabel("MSE [rad²] (runs that did not fail)", fontsize=7)
    for ax in list(axes.flat)[len(scenarios):]:
        ax.axis("off")
    fig.tight_layout()
    paths.append(out / "mse.png")
    fig.savefig(paths[1], dpi=150)
    plt.close(fig)
    for key, name in (("overall", "cd.png"), ("overall_tuned", "cd_tuned.png")):
        overall = result["ranking"].get(key) or {}
        if "critical_difference" in overall:
            paths.append(plot_cd(overall, out / name, result["suite"] + (" (tuned gains)" if key != "overall" else "")))
    return paths


def plot_cd(overall: dict[str, Any], path: Path, suite: str) -> Path:
    """A critical-difference diagram (Demsar 2006): mean ranks on an axis, the CD as a bar, and a line
    joining each group of laws whose mean ranks differ by less than the CD."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ranks = overall["mean_ranks"]
    cd, k = overall["critical_difference"], len(overall["laws"])
    values = [r["mean_rank"] for r in ranks]
    groups = _cd_groups(values, cd)
    pad = 0.5 * (k - 1)   # the labels' room on each side: 2.5 of the figure's 10 inches
    fig, ax = plt.subplots(figsize=(10.0, 1.6 + 0.3 * (len(ranks) + 1) / 2 + 0.12 * len(groups)))
    ax.set_xlim(1 - pad, k + pad)
    ax.axhline(0, xmin=pad / (k - 1 + 2 * pad), xmax=(k - 1 + pad) / (k - 1 + 2 * pad), color="black", lw=1)
    for x in range(1, k + 1):
        ax.plot([x, x], [0, 0.15], color="black", lw=1)
        ax.text(x, 0.35, str(x), ha="center", fontsize=8)
    ax.plot([1, 1 + cd], [1.3, 1.3], color="tab:red", lw=3)
    ax.text(1 + cd / 2, 1.55, f"CD = {cd:.2f}", ha="center", fontsize=8, color="tab:red")
    for level, (i, j) in enumerate(groups):
        ax.plot([values[i], values[j]], [-0.25 - 0.12 * level] * 2, color="black", lw=3)
    top = -0.25 - 0.12 * len(groups) - 0.3   # the labels start below the lowest bar
    half = (len(ranks) + 1) // 2
    # Demsar's layout: the better half to the left, best on top, the rest to the right, worst on top,
    # so that no line crosses another or a label.
    for row, (r, side) in enumerate([(r, -1) for r in ranks[:half]] + [(r, 1) for r in ranks[half:][::-1]]):
        y = top - 0.5 * (row if side < 0 else row - half)
        edge = 1 - 0.1 if side < 0 else k + 0.1
        ax.plot([r["mean_rank"], r["mean_rank"], edge], [0, y, y], color="gray", lw=0.8)
        ax.text(edge + 0.05 * side, y, f"{entry_title(r['law'])} ({r['mean_rank']:.2f})",
                va="center", ha="right" if side < 0 else "left", fontsize=8)
    ax.set_ylim(top - 0.5 * half - 0.2, 2)
    ax.axis("off")
    f = overall["friedman"]
    ax.set_title(f"{suite}: mean ranks over {overall['blocks']} scenarios (Friedman p = {f['p']:.2g})\n"
                 "laws joined by a bar cannot be separated", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def _cd_groups(values: list[float], cd: float) -> list[tuple[int, int]]:
    """The maximal runs (i, j) of sorted mean ranks whose spread is below the critical difference:
    the bars of a CD diagram, each not inside another."""
    groups: list[tuple[int, int]] = []
    for i in range(len(values)):
        j = max(j for j in range(i, len(values)) if values[j] - values[i] < cd)
        if j > i and not any(g[0] <= i and j <= g[1] for g in groups):
            groups.append((i, j))
    return groups


#: An interval from fewer runs than this is marked as such in the leaderboard (a bootstrap of 2 runs is no interval).
FEW_RUNS = 10


def _fmt(stat: dict | None) -> str:
    if not stat or stat["mean"] is None:
        return "n/a"
    lo, hi = stat["ci95"]
    few = f" (n = {stat['n']})" if stat.get("n", FEW_RUNS) < FEW_RUNS else ""
    return f"{stat['mean']:.3g} [{lo:.3g}, {hi:.3g}]{few}"


def _rate(failures: dict) -> str:
    if failures["rate"] is None:
        return "n/a"
    lo, hi = failures["ci95"]
    return f"{failures['count']} ({failures['rate']:.0%} [{lo:.0%}, {hi:.0%}])"


def leaderboard_markdown(result: dict[str, Any], command: str) -> str:
    """The leaderboard: overall the score (absolute, under a protocol) and the base laws' mean ranks with
    Friedman's test and Nemenyi's critical difference; per scenario the laws by mean per-draw rank with
    their failures (Wilson interval), the metrics over the runs that did not fail, and the pairs the
    paired tests cannot separate."""
    overall = result["ranking"]["overall"]
    lines = [f"# FTC benchmark, {result['suite']}", "", f"Made by `{command}`."]
    if result.get("protocol"):
        lines += ["", f"Protocol digest `{result['protocol']}` (`benchmark/{result['suite']}/protocol.yaml`)."]
    for source in result.get("sources", []):
        lines += ["", f"From `{source['file']}` (sha256 `{source['sha256']}`), {len(result['runs']):,} runs."]
    lines += ["", "## Overall", ""]
    scores = (result.get("scores") or {}).get("laws", {})
    tuned = result["ranking"].get("overall_tuned") or {}
    mean_ranks = {r["law"]: r["mean_rank"] for o in (overall, tuned) for r in o.get("mean_ranks", [])}
    laws = list(dict.fromkeys(c["law"] for c in result["cells"]))
    fails = {law: [c["metrics"]["failures"] for c in result["cells"] if c["law"] == law] for law in laws}
    common = (result.get("scores") or {}).get("common_scenarios") or []
    lines += ["| law | variant of | gains | score (vs " + str((result.get("scores") or {}).get("reference_law", "-"))
              + f", lower better) | scenarios scored | score over the {len(common)} scenarios every entry ran | "
              "mean rank (base laws, among their gains) | failed runs |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    order = sorted(laws, key=lambda law: (scores.get(law, {}).get("score") is None,
                                          scores.get(law, {}).get("score") or 0.0, mean_ranks.get(law, 99.0), law))
    for law in order:
        score = scores.get(law, {}).get("score")
        failed = sum(f["count"] for f in fails[law])
        ran = sum(c["metrics"]["n"] - c["metrics"]["refused"] for c in result["cells"] if c["law"] == law)
        variant = parse_entry(base_law(law))[0] if base_law(law) != law else ""
        rank = f"{mean_ranks[law]:.2f}" if law in mean_ranks else "-"
        mine = scores.get(law, {})
        same = mine.get("score_common")
        lines.append(f"| `{law}` | {variant} | {parse_entry(law)[1]} | {'n/a' if score is None else f'{score:+.3f}'} | "
                     f"{mine.get('scenarios', '-')} | {'n/a' if same is None else f'{same:+.3f}'} | "
                     f"{rank} | {failed} of {ran} |")
    for o, which in ((overall, "printed"), (tuned, "tuned")):
        if "friedman" in o:
            f = o["friedman"]
            lines += ["", f"At {which} gains, Friedman's test over {o['blocks']} scenarios and {len(o['laws'])} base "
                      f"laws: chi2 = {f['statistic']:.2f}, p = {f['p']:.2g}; Nemenyi's critical difference at 5 %: "
                      f"{o['critical_difference']:.2f} ranks (two laws whose mean ranks differ by less cannot be "
                      "separated). Variants are ranked within their base law's group, not as ranks of their own."]
    pairs = [p for per in result["ranking"]["per_scenario"].values() for p in per["pairs"]]
    if pairs:
        lines += ["", f"Paired per scenario (Wilcoxon signed-rank on the per-draw MSE, Holm-corrected within each of "
                  f"the {len(result['ranking']['per_scenario'])} scenarios, 5 %): "
                  f"{_separated(pairs)} of {len(pairs)} pairs separated."]
    lines += _tuned_lines(result.get("tuned_sets") or [])
    by = {(c["scenario"], c["law"]): c for c in result["cells"]}
    for s in result["scenarios"]:
        per = result["ranking"]["per_scenario"][s["name"]]
        lines += ["", f"## {s['name']}", "", s.get("description", ""), "",
                  "| rank | law | mean draw rank | failed | MSE [rad²] mean [95 % CI] | median MSE | "
                  "peak \\|e\\| after onset [rad] | settling to 1e-3 rad [s] (never) | RMS torque [Nm] | "
                  "TV/s [Nm/s] | chatter | over limits [s] | detection delay [s] | false alarms |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for o in per["order"]:
            m = by[(s["name"], o["law"])]["metrics"]
            med = "n/a" if m["mse"]["median"] is None else f"{m['mse']['median']:.3g}"
            lines.append(f"| {o['rank']} | `{o['law']}` | {o['mean_draw_rank']:.2f} | {_rate(m['failures'])} | "
                         f"{_fmt(m['mse'])} | {med} | {_fmt(m['peak_after'])} | {_fmt(m['settling_s'])} "
                         f"({m['not_settled']}) | {_fmt(m['rms_torque'])} | {_fmt(m['tv_per_s'])} | "
                         f"{_fmt(m['chatter'])} | {_fmt(m['over_limit_s'])} | {_fmt(m['detect_delay_s'])} | "
                         f"{_fmt(m['false_alarms'])} |")
        same = [f"`{p['a']}` ~ `{p['b']}`" for p in per["pairs"] if p["indistinguishable"]]
        lines += ["", f"Paired over {per['draws']} draws (Wilcoxon signed-rank, Holm-corrected, 5 %): "
                  f"{_separated(per['pairs'])} of {len(per['pairs'])} pairs separated"
                  + ("; indistinguishable: " + ", ".join(same) if same else "") + "."]
    lines += ["", "Metrics are over the runs that did not fail (the protocol's criterion), labelled so; a failed "
              "run ranks below every run of its draw that did not fail. `(never)`: runs that never settled. "
              f"`(n = K)`: an interval from fewer than {FEW_RUNS} runs, indicative only."]
    return "\n".join(lines) + "\n"


def _separated(pairs: list[dict[str, Any]]) -> int:
    """How many of a scenario's (or several scenarios') paired tests separated their two laws."""
    return sum(not p["indistinguishable"] for p in pairs)


def _tuned_lines(sets: list[dict[str, Any]]) -> list[str]:
    """The tuned sets the entries ``LAW@tuned`` ran, with the gains the tuner left at a search bound."""
    if not sets:
        return []
    lines = ["", "Tuned sets (`scripts/tune-suite`, the same seeded budget per law on the training suite):", "",
             "| robot | law | file | trials | best trial | objective (training) | at a search bound |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for t in sets:
        bound = "not said" if t["at_bound"] is None else (", ".join(f"`{b}`" for b in t["at_bound"]) or "none")
        study = [("-" if t.get(k) is None else f"{t[k]:{f}}") for k, f in (("trials", "d"), ("best_trial", "d"),
                                                                           ("objective", ".3g"))]
        lines.append(f"| {t['robot']} | `{t['law']}` | `{t['file']}` | {' | '.join(study)} | {bound} |")
    return lines


def write_outputs(result: dict[str, Any], out: Path, command: str, plots: bool = True) -> None:
    """``leaderboard.md``, ``benchmark.json`` and (with ``plots``) ``ranks.png``, ``mse.png`` and ``cd.png``
    in ``out``; the results file ``runs.csv`` (one row per run) is written as the runs finish."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "leaderboard.md").write_text(leaderboard_markdown(result, command))
    (out / "benchmark.json").write_text(jsonio.dumps({k: v for k, v in result.items() if k != "runs"}))
    if plots:
        plot_benchmark(result, out)


def _entry_order(entry: str) -> tuple:
    """Registered laws in the registry's order (each at printed, then tuned gains), then any other by name."""
    law, gains = parse_entry(entry)
    return (law not in LAWS, list(LAWS).index(law) if law in LAWS else 0, law, gains != PRINTED)


def compare(files: list[Path]) -> dict[str, Any]:
    """The leaderboard of results files (``runs.csv`` of ``ftc-ros benchmark --out``, CSV or Parquet): a law
    run alone compared with published rows. Rows of two protocols (or of a protocol and none) are refused."""
    rows: list[dict[str, Any]] = []
    for f in files:
        if not Path(f).is_file():
            raise BenchmarkError(f"{f}: no such results file")
        rows += read_results(Path(f))
    if not rows:
        raise BenchmarkError("the results files hold no runs")
    digests = {str(r.get("protocol") or "") for r in rows}
    if len(digests) > 1:
        raise BenchmarkError(f"rows of {len(digests)} protocols ({', '.join(sorted(d or 'none' for d in digests))}): "
                             "results of two protocols do not compare")
    seen: dict[str, dict[str, Any]] = {}
    for r in rows:   # one row per entry and run id: the same run in two files counts once
        seen.setdefault(_key(r), r)
    rows = list(seen.values())
    suite = str(rows[0].get("suite") or "")
    protocol = load_protocol(share_dir() / "benchmark" / suite) if suite else None
    if protocol is not None and protocol.digest != digests.pop():
        protocol = None   # rows of another version of the file: no scores against a protocol they did not run
    known = {}   # the suite's own scenarios (description, scored joints) where this package has the suite
    if protocol is not None:
        known = {s.name: {"name": s.name, "description": s.description, "scored": s.scored}
                 for s in load_suite(share_dir() / "benchmark" / suite, None, None)}
    scenarios = [known.get(s, {"name": s, "description": "", "scored": []})
                 for s in dict.fromkeys(r["scenario"] for r in rows)]
    laws = sorted(dict.fromkeys(r["law"] for r in rows), key=_entry_order)
    for r in rows:
        r["k"] = int(r["k"])
    result = leaderboard(rows, scenarios, laws, suite or "results", protocol)
    if suite and any(parse_entry(law)[1] == TUNED for law in laws):
        result["tuned_sets"] = tuned_sets(share_dir() / "benchmark" / suite)
    result["sources"] = [{"file": Path(f).name, "sha256": hashlib.sha256(Path(f).read_bytes()).hexdigest()}
                         for f in files]   # what the page was made from: a test compares the published file
    return result

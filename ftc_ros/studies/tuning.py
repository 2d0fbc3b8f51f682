"""Gain tuning with Optuna: a law's gains against the MSE over one scenario or a Monte Carlo set.

Search space, from the law's gains dataclass (so a plugin law is tunable too): a per-joint gain
keeps its default's proportions between joints and is scaled by a log-uniform factor in
[1/10, 10] (``--search-low``, ``--search-high``); a positive scalar is log-uniform in [default/10,
10 default], and so is a fraction that sets a time scale (``scale=True``: the ESO's epsilon, below 0.95); a
fractional power (rule ``unit_open``) is uniform in [0.05, 0.95]; choices, orders and
gains whose default is 0 (options outside the paper) stay as they are, and so do settings the law is
told rather than gains (``tuned=False``: the actuators' limits of ``aftc_stsmc_aw``).

Objective: the mean over the scenarios of the sum over joints of Table 2's MSE, times a penalty
1 + 10 x (how far the commanded torque exceeds the URDF effort limit, relative); a scenario that
diverges (the safety brake) costs ``DIVERGED``. A trial's scenarios run as one batch
(:func:`ftc_ros.run.batch.simulate_many`), so a trial is not stopped part-way (no pruner: the
whole set costs about what two or three single runs did). The study lives in an Optuna storage
(SQLite file by default, any URL, e.g. PostgreSQL, shared by several processes and machines);
rerunning resumes it.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import yaml

from ..laws import gains_for, law_class
from ..laws.base import told_settings
from ..params.objects import per_joint
from ..run.batch import simulate_many
from ..run.scenario import Scenario
from .benchmark import load_suite
from .study import parse_study, run_parameters

DIVERGED = 1.0e3          # rad^2: worse than any run that stays in the sane range
EFFORT_PENALTY = 10.0
#: The default Monte Carlo of faults for robust tuning (``--scenarios K``).
FAULT_DRAWS = {"fault.joint": {"choice": ["joint1", "joint2", "joint3"]}, "fault.onset": {"uniform": [2.0, 8.0]},
               "fault.rho.amplitude": {"uniform": [0.0, 0.6]}, "fault.bias.amplitude": {"uniform": [20.0, 100.0]}}


#: The factors of a positive gain's default the search spans by default.
SEARCH_LOW, SEARCH_HIGH = 0.1, 10.0
UNIT_TOP = 0.95   # the top of a search in (0, 1)


def centre_on_base_law(law: str, base: dict[str, Any], n: int) -> tuple[dict[str, Any], str | None]:
    """The parameters a search of ``law``'s gains is centred on. A variant whose gains do not fit this robot
    (its defaults are the TX60L's three joints and the robot's file has no section for it) starts from its
    base law's gains here, field by field, its own extra fields at their defaults; returns them and a line
    saying so (None: ``base`` as it is). Only the search's centre: the printed variant stays refused there."""
    try:
        gains_for(law, base, n)
        return base, None
    except ValueError as refusal:
        parent = getattr(law_class(law), "base_law", None)
        if not parent or parent == law:
            raise
        shared = {f.name for f in dataclasses.fields(law_class(parent).Gains)}
        filled = {**base, **{f"{law}.{k}": base[f"{parent}.{k}"] for k in shared if f"{parent}.{k}" in base}}
        try:
            gains_for(law, filled, n)
        except ValueError:
            raise refusal from None
        return filled, (f"Search centred on {parent}'s gains for this robot ({law} has none of its own for "
                        f"{n} joints; its own fields at their defaults)")


def search_space(law: str, base: dict[str, Any], n: int, low: float = SEARCH_LOW,
                 high: float = SEARCH_HIGH) -> dict[str, tuple[str, float, float, Any]]:
    """name -> (kind, lo, hi, default) of every tuned gain: positive gains from ``low`` to ``high`` times their
    default (another robot's defaults may be far off: its search may reach further down)."""
    space, gains = {}, law_class(law).Gains
    told = told_settings(gains)
    for f in dataclasses.fields(gains):
        meta, key = f.metadata, f"{law}.{f.name}"
        rule = meta.get("rule")
        if rule in ("choice", "order") or f.name in told:
            continue
        if meta.get("vector"):
            default = per_joint({key: base.get(key, list(f.default))}, key, n).tolist()
            if rule in ("unit_open", "unit_halfopen"):   # the default inside the range: trial 0 is exact
                lo = min(0.05 if rule == "unit_open" else 0.0, min(default))
                space[key] = ("uniform", lo, max(UNIT_TOP, max(default)), default)
            elif any(v > 0 for v in default):
                space[key] = ("scale", low, high, default)
            continue
        default = float(base.get(key, f.default))
        if meta.get("scale") and default > 0:   # a time scale in (0, 1): log-uniform around it, below 1
            space[key] = ("log", default * low, min(default * high, UNIT_TOP), default)
        elif rule in ("unit_open", "unit_halfopen"):
            lo = min(0.05 if rule == "unit_open" else 0.0, default)
            space[key] = ("uniform", lo, max(UNIT_TOP, default), default)
        elif default > 0:
            space[key] = ("log", default * low, default * high, default)
    return space


def suggest(trial, space) -> dict[str, Any]:
    """The trial's gains, as flat parameters."""
    out = {}
    for key, (kind, lo, hi, default) in space.items():
        if kind == "scale":
            s = trial.suggest_float(f"{key}:scale", lo, hi, log=True)
            out[key] = [v * s for v in default]
        elif kind == "uniform":
            v = trial.suggest_float(key, lo, hi)
            out[key] = [v] * len(default) if isinstance(default, list) else v
        else:
            out[key] = trial.suggest_float(key, lo, hi, log=True)
    return out


def default_params(space) -> dict[str, float]:
    """The trial parameters (Optuna's names) that reproduce the current gains."""
    out = {}
    for key, (kind, lo, hi, default) in space.items():
        if kind == "scale":
            out[f"{key}:scale"] = 1.0
        else:
            value = default[0] if isinstance(default, list) else default
            out[key] = min(max(float(value), lo), hi)
    return out


def gains_of(params: dict[str, Any], space) -> dict[str, Any]:
    """Flat gains from a trial's ``params`` (Optuna's names) without a trial."""
    out = {}
    for key, (kind, _, _, default) in space.items():
        if kind == "scale":
            out[key] = [v * params[f"{key}:scale"] for v in default]
        elif kind == "uniform" and isinstance(default, list):
            out[key] = [params[key]] * len(default)
        else:
            out[key] = params[key]
    return out


#: A tuned value this close to a search bound (the share of the range, on the log scale for log and scale gains)
#: is flagged: the optimum may lie beyond the range searched.
AT_BOUND_SHARE = 0.02


def at_bounds(params: dict[str, Any], space) -> list[str]:
    """The gains of a trial's ``params`` (Optuna's names) at a bound of ``space``, as ``name (low|high)``."""
    import math
    flagged = []
    for key, (kind, lo, hi, _) in space.items():
        value = params[f"{key}:scale" if kind == "scale" else key]
        if kind in ("scale", "log"):
            value, lo, hi = math.log(value), math.log(lo), math.log(hi)
        margin = AT_BOUND_SHARE * (hi - lo)
        if value <= lo + margin or value >= hi - margin:
            flagged.append(f"{key} ({'low' if value <= lo + margin else 'high'})")
    return flagged


def scenarios(base: dict[str, Any], law: str, count: int, seed: int, n: int) -> list[dict[str, Any]]:
    """The paper's scenario (count = 0) or ``count`` seeded fault draws (:data:`FAULT_DRAWS`)."""
    if count <= 0:
        return [{**base, "control_law": law}]
    study = parse_study({"laws": [law], "runs": count, "seed": seed, "random": FAULT_DRAWS})
    return [run_parameters(base, c, n) for c in study.configurations()]


def training_set(directory: Path, law: str, draws: int) -> tuple[list[dict[str, Any]], Any]:
    """The runs of a training suite (``benchmark/suite-v3/training``: scenario files the benchmark never
    scores, under its suite's protocol) for ``law``: ``draws`` per scenario; and the protocol."""
    suite = load_suite(Path(directory), draws, None)
    flats = []
    for s in suite:
        s.study.laws = [law]
        flats += [run_parameters(s.base, c, len(s.joint_names)) for c in s.study.configurations()]
    return flats, suite[0].protocol


def cost(flat: dict[str, Any]) -> tuple[float, dict]:
    """The objective of one scenario and what it measured."""
    return costs([flat])[0]


def costs(flats: list[dict[str, Any]], protocol=None) -> list[tuple[float, dict]]:
    """The objective of each scenario (simulated as one batch where they can share it, each row equal to
    its single run) and what it measured; a configuration the law refuses raises ValueError. Under a
    ``protocol`` (tuning on its training suite) a failed run (its criterion) costs DIVERGED and the torque
    penalty is against the real actuators' limits it pins, not the URDF's."""
    scenarios = [Scenario.from_params(flat) for flat in flats]
    return [_cost(result, protocol) for result in simulate_many(scenarios)]


def _cost(result, protocol=None) -> tuple[float, dict]:
    if isinstance(result, Exception):   # the numerics gave out
        return DIVERGED, {"diverged": True, "error": str(result)[:200]}
    verdict = result.verdict()
    mse, excess = verdict["mse_sum"], verdict["effort_excess"]
    if verdict["diverged"]:
        return DIVERGED, {"diverged": True}
    if protocol is not None:
        robot = str(result.params.get("robot_description_file") or "")
        failed, why = protocol.failure.failed(result.t, result.e, braked=False)
        if failed:
            return DIVERGED, {"diverged": False, "failed": why}
        limits = protocol.limits.get(robot)
        if limits:
            excess = float((abs(result.tau_cmd) / limits).max() - 1.0)
    penalty = 1.0 + EFFORT_PENALTY * max(0.0, excess)
    return mse * penalty, {"mse": mse, "effort_excess": excess, "diverged": False}


def objective_factory(law: str, base: dict[str, Any], space, scenario_set: list[dict[str, Any]], protocol=None):
    """Optuna's objective: a trial's gains -> the mean over the scenarios of Table 2's MSE summed over joints,
    plus the effort penalty; a divergence costs DIVERGED. The scenarios of a trial run as one batch; what
    each measured is a user attribute of the trial."""
    import optuna

    def objective(trial) -> float:
        gains = suggest(trial, space)
        try:
            measured = costs([{**flat, **gains} for flat in scenario_set], protocol)
        except ValueError as exc:   # gains the law refuses (a rule the space did not know): infeasible
            trial.set_user_attr("refused", str(exc))
            raise optuna.TrialPruned(f"refused: {exc}") from None
        for i, (_, info) in enumerate(measured):
            trial.set_user_attr(f"scenario{i}", info)
        return sum(value for value, _ in measured) / len(scenario_set)
    return objective


def failed_runs(trial) -> int:
    """How many of a trial's scenarios failed (diverged, or the protocol's failure criterion)."""
    infos = [info for key, info in trial.user_attrs.items() if key.startswith("scenario") and isinstance(info, dict)]
    return sum(1 for info in infos if info.get("diverged") or info.get("failed"))


def open_study(name: str, storage: str, seed: int | None = None):
    """The Optuna study ``name`` in ``storage`` (created, or resumed); a clear error when unreachable. The TPE
    sampler is seeded with ``seed``: the same seed and budget on a new study give the same trials (a resumed
    study's sampler starts again from the seed, so its later trials differ from an uninterrupted run's)."""
    import optuna
    try:
        return optuna.create_study(study_name=name, storage=storage, direction="minimize", load_if_exists=True,
                                   sampler=optuna.samplers.TPESampler(seed=seed))
    except Exception as exc:  # noqa: BLE001 - sqlalchemy and the drivers raise their own types
        raise ValueError(f"cannot open the Optuna storage {storage!r}: {type(exc).__name__}: "
                         f"{str(exc).splitlines()[0][:300]}") from None


def gains_file(law: str, gains: dict[str, Any], header: str) -> str:
    """A parameter file of ``law``'s gains alone (a suite's tuned set: ``--params-file`` over the robot's own
    file, or read by the benchmark), with ``header`` as comments."""
    section = {key.split(".", 1)[1]: [float(v) for v in value] if isinstance(value, list) else float(value)
               for key, value in gains.items()}
    lines = "".join(f"# {line}\n" for line in header.splitlines())
    return lines + yaml.safe_dump({"/**": {"ros__parameters": {law: section}}}, sort_keys=False)


def parameter_file(base_file: Path, law: str, gains: dict[str, Any], header: str) -> str:
    """A complete ROS 2 parameter file: ``base_file`` with the tuned gains in place (so that
    ``--params-file`` of simulate, experiment and the nodes takes it unchanged)."""
    doc = yaml.safe_load(base_file.read_text()) or {}
    params = doc.setdefault("/**", {}).setdefault("ros__parameters", {})
    section = params.setdefault(law, {})
    for key, value in gains.items():
        section[key.split(".", 1)[1]] = [float(v) for v in value] if isinstance(value, list) else float(value)
    params["control_law"] = law
    lines = "".join(f"# {line}\n" for line in header.splitlines())
    return lines + yaml.safe_dump(doc, sort_keys=False)

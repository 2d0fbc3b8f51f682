"""Studies: grids and Monte Carlo draws over any parameter, one tidy row per run (no ROS).

A study file (YAML)::

    laws: [ftsmc, nn_stsmc]          # or "all"
    runs: 200                        # Monte Carlo draws (per grid point), per law
    seed: 1                          # the draws are reproducible: run k of law L always gets the same
    duration: 10.0                   # optional; and any parameter under "set"
    set: {uncertainty.enabled: true}
    grid:                            # optional: the cartesian product of these values
      nn_stsmc.eta: [0.001, 0.01, 0.1]
    random:                          # optional: one draw of each per run
      fault.joint: {choice: [joint1, joint2, joint3]}
      fault.onset: {uniform: [2.0, 8.0]}
      fault.rho.amplitude: {uniform: [0.0, 0.6]}
      fault.bias.amplitude: {normal: [80.0, 20.0]}
      uncertainty.scale: {loguniform: [0.5, 2.0]}   # multiplies Eq. 46's coefficients
      initial_error: {normal: [0.0, 0.01]}          # rad added to q(0) = q_d(0), per joint

Distributions: ``uniform: [lo, hi]``, ``loguniform: [lo, hi]``, ``normal: [mean, sd]``,
``choice: [values]``, ``integer: [lo, hi]`` (inclusive). Every name is checked against the
nodes' parameters before anything runs (with the closest valid names), and every range must be
non-empty; the refusal names the file's line.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..arm.model import RobotModel
from ..arm.resources import robot_urdf
from ..laws import LAWS, PAPER_LAWS
from ..params.events import parse_events
from ..params.record import value_in
from ..params.schema import all_defaults, check_events, check_type, known_parameters, unknown_message
from ..run.batch import simulate_many
from ..run.scenario import Scenario
from ..run.simulator import SimResult
from ..wire import yamlio

#: Study-only names: not node parameters, turned into them per run.
SPECIAL = {"uncertainty.scale": "multiplies uncertainty.coulomb and uncertainty.viscous",
           "initial_error": "rad added to every joint's q(0) (a per-joint draw)"}
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "choice", "integer")


class StudyError(ValueError):
    """A study file that cannot run, with the line that is wrong."""


@dataclass
class Study:
    """A validated study: what to run, without having run anything."""

    laws: list[str]
    runs: int = 1
    seed: int = 0
    settings: dict[str, Any] = field(default_factory=dict)
    grid: dict[str, list] = field(default_factory=dict)
    random: dict[str, tuple[str, list]] = field(default_factory=dict)
    params_file: str | None = None

    def grid_points(self) -> list[dict[str, Any]]:
        """Every combination of the grid axes (one empty point without a grid)."""
        names = list(self.grid)
        return [dict(zip(names, combo)) for combo in itertools.product(*(self.grid[n] for n in names))] or [{}]

    def draw(self, law: str, point: int, k: int) -> dict[str, Any]:
        """Run k's random values at grid point ``point``: seeded by (seed, point, k) and the same for
        every law (common random numbers: the laws are compared on the same faults, draw by draw)."""
        digest = int(hashlib.sha256(f"{point}/{k}".encode()).hexdigest()[:8], 16)
        rng = np.random.default_rng([self.seed, digest])
        return {name: _sample(rng, kind, args) for name, (kind, args) in self.random.items()}

    def configurations(self) -> list[dict[str, Any]]:
        """Every run: ``{"law", "point", "k", "values": {name: value}}`` in a fixed order."""
        out = []
        for law in self.laws:
            for p, point in enumerate(self.grid_points()):
                for k in range(self.runs):
                    out.append({"law": law, "point": p, "k": k, "values": {**point, **self.draw(law, p, k)}})
        return out


def _sample(rng, kind: str, args: list):
    if kind == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if kind == "loguniform":
        return float(math.exp(rng.uniform(math.log(args[0]), math.log(args[1]))))
    if kind == "normal":
        return float(rng.normal(args[0], args[1]))
    if kind == "integer":
        return int(rng.integers(args[0], args[1] + 1))
    return args[int(rng.integers(len(args)))]


def _lines(text: str) -> dict[str, int]:
    """The 1-based line of every ``section.key`` (and top-level key) in a YAML mapping document."""
    lines: dict[str, int] = {}
    root = yaml.compose(text)
    if root is None or not isinstance(root, yaml.MappingNode):
        return lines
    for key, value in root.value:
        lines[key.value] = key.start_mark.line + 1
        if isinstance(value, yaml.MappingNode):
            for sub, _ in value.value:
                lines[f"{key.value}.{sub.value}"] = sub.start_mark.line + 1
    return lines


def load_study(path: str | Path) -> Study:
    """Parse and check a study file; :class:`StudyError` names the file, the line and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"study file not found: {path}")
    try:
        doc = yamlio.read_file(path, "study file") or {}
        lines = _lines(path.read_text())
    except yamlio.YamlError as exc:
        raise StudyError(str(exc)) from None
    if not isinstance(doc, dict):
        raise StudyError(f"{path}: a study is a mapping (laws, runs, seed, set, grid, random)")

    def fail(key: str, why: str):
        line = lines.get(key) or lines.get(key.split(".", 1)[0])
        raise StudyError(f"{path}:{line or '?'}: {why}")
    return parse_study(doc, fail)


def parse_study(doc: dict, fail=None) -> Study:
    """A :class:`Study` from a parsed document (``fail(key, why)`` raises with the key's location)."""

    def default_fail(key, why):
        raise StudyError(f"{key}: {why}")
    fail = fail or default_fail
    allowed = {"laws", "runs", "seed", "set", "grid", "random", "duration", "params_file", "events"}
    for key in doc:
        if key not in allowed:
            fail(key, f"unknown key {key!r}; a study has {', '.join(sorted(allowed))}")
    laws = doc.get("laws")   # none: the paper's four; all: every registered law
    laws = list(PAPER_LAWS) if laws is None else list(LAWS) if laws in ("all", ["all"]) else laws
    if not isinstance(laws, list) or not laws or any(law not in LAWS for law in laws):
        fail("laws", f"laws must be a list of {', '.join(LAWS)} (or all), got {doc.get('laws')!r}")
    runs, seed = doc.get("runs", 1), doc.get("seed", 0)
    for key, value in (("runs", runs), ("seed", seed)):
        if isinstance(value, bool) or not isinstance(value, int) or value < (1 if key == "runs" else 0):
            fail(key, f"{key} must be an integer >= {1 if key == 'runs' else 0}, got {value!r}")
    known = known_parameters() | set(SPECIAL)
    settings = dict(doc.get("set") or {})
    if "duration" in doc:
        settings["duration"] = doc["duration"]
    if "duration" in settings and not (isinstance(settings["duration"], (int, float)) and settings["duration"] > 0):
        fail("duration", f"duration must be > 0 s, got {settings['duration']!r}")
    for section in ("set", "grid", "random"):
        body = doc.get(section) or {}
        if not isinstance(body, dict):
            fail(section, f"{section} must be a mapping of parameter names")
        for name in body:
            if name not in known:
                fail(f"{section}.{name}", unknown_message(name, known, "the nodes or a study"))
    defaults = all_defaults()
    for name, value in (doc.get("set") or {}).items():   # every value of its parameter's type, before any run
        if name in defaults:
            _typed(f"set.{name}", name, value, defaults[name], fail)
    if "events" in doc:
        if not isinstance(doc["events"], list):
            fail("events", "events must be a list of T:NODE:NAME=VALUE strings")
        try:
            settings["events"] = event_texts(doc["events"])
        except ValueError as exc:
            fail("events", str(exc))
    grid = {}
    for name, values in (doc.get("grid") or {}).items():
        if not isinstance(values, list) or not values:
            fail(f"grid.{name}", f"grid {name}: a non-empty list of values, got {values!r}")
        for value in values if name in defaults else ():
            _typed(f"grid.{name}", name, value, defaults[name], fail)
        grid[name] = values
    random = {}
    for name, spec in (doc.get("random") or {}).items():
        random[name] = _distribution(name, spec, lambda why, n=name: fail(f"random.{n}", why))
    clash = set(grid) & set(random)
    if clash:
        fail("random", f"{sorted(clash)} both on the grid and drawn at random")
    return Study(laws, runs, seed, settings, grid, random, doc.get("params_file"))


def _typed(key: str, name: str, value: Any, default: Any, fail) -> None:
    try:
        check_type(name, value, default)
    except ValueError as exc:
        fail(key, str(exc))


def event_texts(items: list) -> list[str]:
    """Scheduled changes (``T:NODE:NAME=VALUE``), parsed and checked, in time order."""
    events = parse_events(items)
    check_events(events)
    return [e.text() for e in events]


def _distribution(name: str, spec: Any, fail) -> tuple[str, list]:
    if not isinstance(spec, dict) or len(spec) != 1:
        fail(f"random {name}: one distribution, e.g. {{uniform: [0, 1]}}; one of {', '.join(DISTRIBUTIONS)}")
    (kind, args), = spec.items()
    if kind not in DISTRIBUTIONS:
        fail(f"random {name}: unknown distribution {kind!r}; one of {', '.join(DISTRIBUTIONS)}")
    if not isinstance(args, list) or not args:
        fail(f"random {name}: {kind} needs a non-empty list, got {args!r}")
    if kind == "choice":
        return kind, args
    if len(args) != 2 or not all(isinstance(a, (int, float)) and not isinstance(a, bool) and math.isfinite(a)
                                 for a in args):
        fail(f"random {name}: {kind} needs two finite numbers, got {args!r}")
    lo, hi = args
    if kind in ("uniform", "loguniform", "integer") and not lo < hi:
        fail(f"random {name}: {kind} [{lo}, {hi}] is an empty range (needs lo < hi)")
    if kind == "loguniform" and lo <= 0:
        fail(f"random {name}: loguniform needs 0 < lo, got {lo}")
    if kind == "normal" and not hi > 0:
        fail(f"random {name}: normal [mean, sd] needs sd > 0, got {hi}")
    return kind, [int(a) for a in args] if kind == "integer" else [float(a) for a in args]


def run_parameters(base: dict[str, Any], config: dict[str, Any], n: int) -> dict[str, Any]:
    """The flat parameters of one run: ``base`` with the run's values (study-only names resolved)."""
    flat = {**base, "control_law": config["law"]}
    for name, value in config["values"].items():
        if name == "uncertainty.scale":
            for key in ("uncertainty.coulomb", "uncertainty.viscous"):
                flat[key] = (np.broadcast_to(np.asarray(value_in(flat, key), float), (n,)) * value).tolist()
        elif name == "initial_error":
            q0 = np.asarray(value_in(flat, "initial_positions"), float)
            flat["initial_positions"] = (q0 + value).tolist()
        else:
            flat[name] = value
    return flat


def run_id(config: dict[str, Any], base: dict[str, Any] | None = None) -> str:
    """A stable id of a run's configuration and its base parameters (resume skips ids already in the
    table; a table from another parameter file or other gains is not taken for this one)."""
    text = json.dumps({"law": config["law"], "values": config["values"], "base": base or {}}, sort_keys=True,
                      default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def settings_id(base: dict[str, Any]) -> str:
    """A digest of every setting that changes a run besides its drawn values (duration, control period,
    overrides, robot, the parameter file's values, events): a table holds the runs of one setting."""
    return hashlib.sha256(json.dumps(base, sort_keys=True, default=str).encode()).hexdigest()[:12]


def settings_columns(base: dict[str, Any]) -> dict[str, Any]:
    """The settings a reader of the table wants to see beside each row (and their digest)."""
    return {"settings": settings_id(base), "duration": value_in(base, "duration"),
            "control_period": value_in(base, "control_period"), "robot": value_in(base, "robot_description_file"),
            "events": json.dumps([e for e in value_in(base, "events") if e])}


def study_size(study: Study) -> int:
    """Runs in the study, without listing them."""
    return len(study.laws) * math.prod(len(v) for v in study.grid.values()) * study.runs


class Refused(ValueError):
    """A configuration the core refuses to build (e.g. rho reaching 1): said, not run."""


def simulate_configurations(base: dict[str, Any], configs: list[dict[str, Any]]) -> list[SimResult | Exception]:
    """Each configuration's run, in batches where runs can share one (:func:`ftc_ros.run.batch.simulate_many`;
    every row equals its single run); a configuration the core refuses is a :class:`Refused` entry, a
    run whose numerics gave out the exception it raised."""
    out: list[SimResult | Exception] = []
    scenarios: dict[int, Scenario] = {}
    for i, config in enumerate(configs):
        try:
            scenarios[i] = Scenario.from_params(run_parameters(base, config, joint_count(base)), model_of(base))
            out.append(None)   # type: ignore[arg-type]
        except ValueError as exc:
            out.append(Refused(str(exc)))
    for i, result in zip(scenarios, simulate_many(list(scenarios.values()))):
        out[i] = result
    return out


def run_many(base: dict[str, Any], configs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Simulate configurations (batched where they can be); their rows, in order (a run that diverges is
    a row with diverged = true; a refused one says why). A row's wall time is its share of its batch's."""
    started = time.perf_counter()
    results = simulate_configurations(base, configs)
    wall = (time.perf_counter() - started) / max(1, len(configs))
    return [_row(base, config, result, wall) for config, result in zip(configs, results)]


def _row(base: dict[str, Any], config: dict[str, Any], result: SimResult | Exception, wall: float) -> dict[str, Any]:
    row: dict[str, Any] = {"id": run_id(config, base), "law": config["law"], "point": config["point"],
                           "k": config["k"], **settings_columns(base)}
    row.update({f"p.{k}": (json.dumps(v) if isinstance(v, list) else v) for k, v in config["values"].items()})
    worker = f"{socket.gethostname()}:{os.getpid()}"
    if isinstance(result, Refused):
        return {**row, "diverged": False, "error": str(result)[:300], "wall_time_s": 0.0, "worker": worker}
    if isinstance(result, Exception):   # numerics gave out
        return {**row, "diverged": True, "error": str(result)[:300], "wall_time_s": wall, "worker": worker}
    m = result.metrics()
    verdict = result.verdict()
    tau = np.abs(result.tau_cmd)
    for i, j in enumerate(result.joint_names):
        row[f"mse.{j}"] = m["mse"][j]
        row[f"peak.{j}"] = float(np.max(np.abs(result.e[:, i])))
        row[f"max_torque.{j}"] = float(tau[:, i].max())
    row["mse_sum"] = float(sum(m["mse"].values()))
    onset = result.fault_onset
    first = result.detections[0] if result.detections else None
    row["detect.t"] = first["t"] if first else None                 # the first diagnosis, if any
    row["detect.joint"] = first["joint"] if first else ""
    row["detect.delay"] = first["t"] - onset if first and onset is not None else None
    row["false_alarm"] = bool(first is not None and (onset is None or first["t"] < onset))
    row["max_torque"] = verdict["max_torque"]
    row["over_effort_limit"] = verdict["over_effort_limit"]
    row["diverged"] = verdict["diverged"]
    row["error"] = ""
    row["wall_time_s"] = wall
    row["worker"] = worker
    return row


_MODELS: dict[str, RobotModel] = {}


def model_of(base: dict[str, Any]) -> RobotModel:
    """The run's robot model (one per URDF and process: building it costs milliseconds, and the runs of a
    batch share it)."""
    urdf = str(robot_urdf(base.get("robot_description_file")))
    if urdf not in _MODELS:
        _MODELS[urdf] = RobotModel(urdf)
    return _MODELS[urdf]


def joint_count(base: dict[str, Any]) -> int:
    """The joint count of the run's robot."""
    return model_of(base).n


def summary_by_law(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per law: runs, diverged, and mean, median, 95th percentile and worst of each MSE column."""
    out = []
    for law in dict.fromkeys(r["law"] for r in rows):
        mine = [r for r in rows if r["law"] == law]
        entry: dict[str, Any] = {"law": law, "runs": len(mine), "diverged": sum(bool(r.get("diverged")) for r in mine)}
        for col in [c for c in mine[0] if c.startswith("mse")]:
            v = np.array([r[col] for r in mine if r.get(col) is not None and np.isfinite(r[col])])
            if v.size:
                entry[col] = {"mean": float(v.mean()), "median": float(np.median(v)),
                              "p95": float(np.percentile(v, 95)), "worst": float(v.max())}
        out.append(entry)
    return out

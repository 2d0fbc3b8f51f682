"""Batched runs: B scenarios of one law, robot and timing simulated at once.

Every run of a study pays the interpreter's price per control period, for arrays of three
numbers; a batch pays it once for B runs. :func:`simulate_batch` steps one law instance on (B, n)
arrays (:meth:`ControlLaw.batched`), the plants together (:class:`~ftc_ros.arm.plant.PlantBatch`:
Eq. 2 in one expression, the compiled RK4 over all rows in one call), and each row's encoders,
link and safety brake in the one closed loop :func:`~ftc_ros.run.simulator.simulate` drives
(:class:`~ftc_ros.run.closed_loop.ClosedLoop`). Each row is the
single run of its scenario, bit for bit (a test pins it for every law with faults, noise, the
link, torque limits and a locked joint): the laws' row-wise arithmetic keeps the single run's
BLAS calls per row, and the plant's rows go through the same compiled step.

What a batch holds in common (:func:`batch_problem` says what differs): the law and its gains,
the robot, the duration, the control period and integration step, the Pinocchio engine, no
scheduled events. What each row has of its own: faults, uncertainty, torque limits, q(0), the
reference, the encoder model and the link. A row whose law output the controller would refuse
(non-finite, beyond ``max_effort``) is run again alone by :func:`simulate`, which resets the law
as the controller node does; the other rows are not touched by it.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence

import numpy as np

from ..arm.plant import PlantBatch
from ..laws import ControlLaw, gains_for, law_class, make_law
from ..laws.base import is_batchable
from ..laws.detection import detector_for
from ..wire.messages import Reference
from ..wire.timebase import ns_to_seconds
from .closed_loop import ClosedLoop
from .controller_run import ControllerRun
from .plant_run import LockstepRun, SafeRange
from .scenario import Scenario
from .simulator import SimResult, sample_count, simulate

#: Runs per batch in studies: past 32 the per-row work (the RK4's ABA calls) dominates; 64 buys 2-7 %
#: on Pinocchio and about 16 % on the serial engine's lanes, and the cut is bounded by the workers too
#: (docs/performance-notes.md; ``ftc-ros bench core``'s last table: us per row-period for B = 1 ... 64).
BATCH_SIZE = 32


def _alone(s: Scenario) -> str | None:
    """Why ``s`` runs alone whatever the others are (None: it can share a batch)."""
    if s.plant_params.engine == "mujoco":
        return "the MuJoCo engine (batches run on the compiled step)"
    if s.events:
        return "scheduled events (a batch runs one configuration from start to end)"
    if s.trajectory is None:
        return "no reference for the robot's joints"
    try:
        if not is_batchable(law_class(s.law_name)):
            return f"{s.law_name} does not declare batchable = True (its step may not work on (B, n) arrays)"
        gains_for(s.law_name, s.params, s.model.n)
    except ValueError as exc:
        return str(exc)
    return None


def _shared(s: Scenario) -> dict:
    """What the rows of one batch must have in common, by name."""
    gains = gains_for(s.law_name, s.params, s.model.n)
    return {"law": s.law_name, "engine": s.plant_params.engine, "robot": s.model.urdf_digest,
            "duration": s.duration, "control_period": s.control_period, "integration_step": s.integration_step,
            "max_effort": s.controller_params.max_effort,
            "payload_scale (the plants' arms)": s.plant_params.payload_scale,
            "gains": tuple((f.name, repr(np.asarray(getattr(gains, f.name)).tolist()))
                           for f in dataclasses.fields(gains))}


def batch_key(scenario: Scenario) -> tuple | None:
    """What a scenario shares with the others of its batch (scenarios with equal keys can be one
    batch); None: it runs alone (:func:`batch_problem` says why)."""
    return None if _alone(scenario) else tuple(_shared(scenario).values())


def batch_problem(scenarios: Sequence[Scenario]) -> str | None:
    """Why ``scenarios`` cannot run as one batch (None: they can)."""
    if not scenarios:
        return "no scenarios"
    for s in scenarios:
        reason = _alone(s)
        if reason:
            return reason
    first = _shared(scenarios[0])
    for s in scenarios[1:]:
        other = _shared(s)
        differ = [name for name in first if first[name] != other[name]]
        if differ:
            return f"different {', '.join(differ)}"
    return None


def groups(keys: Sequence, size: int = BATCH_SIZE) -> list[list[int]]:
    """Indices grouped by equal key (None: alone), in first-seen order, each group split into
    near-equal parts of at most ``size`` (50 runs: 25 + 25, not 32 + 18, so parallel workers end together)."""
    by_key: dict = {}
    out: list[list[int]] = []
    for i, key in enumerate(keys):
        if key is None:
            out.append([i])
        else:
            by_key.setdefault(key, []).append(i)
    for members in by_key.values():
        parts = -(-len(members) // max(1, size))
        out += [list(chunk) for chunk in np.array_split(members, parts)]
    return sorted(out, key=lambda g: g[0])


RUN_ERRORS = (ValueError, FloatingPointError, np.linalg.LinAlgError)


def simulate_many(scenarios: Sequence[Scenario], size: int = BATCH_SIZE) -> list[SimResult | Exception]:
    """Each scenario's run, those that can share a batch in batches of at most ``size`` (1: every run
    alone), in order; a run whose numerics give out (ValueError, FloatingPointError, LinAlgError) has
    the exception as its entry. A batch that raises is run again row by row, so that only the row
    that raises carries it."""
    out: list[SimResult | Exception] = [None] * len(scenarios)   # type: ignore[list-item]
    for group in groups([batch_key(s) for s in scenarios], size):
        if len(group) > 1:
            try:
                for i, result in zip(group, simulate_batch([scenarios[i] for i in group])):
                    out[i] = result
                continue
            except RUN_ERRORS:
                pass
        for i in group:
            try:
                out[i] = simulate(scenarios[i])
            except RUN_ERRORS as exc:
                out[i] = exc
    return out


def simulate_batch(scenarios: Sequence[Scenario], progress: Callable[[float], None] | None = None) -> list[SimResult]:
    """Run ``scenarios`` as one batch; one :class:`SimResult` per scenario, in order, each equal to
    ``simulate(scenario)``. Raises ValueError when they cannot share a batch (:func:`batch_problem`)."""
    problem = batch_problem(scenarios)
    if problem:
        raise ValueError(f"these scenarios cannot run as one batch: {problem}")
    started = time.perf_counter()
    run = _BatchRun(list(scenarios))
    run.loop(progress)
    wall = time.perf_counter() - started
    # a refused row: the controller would have reset the law, which the single run does
    return [simulate(s) if run.closed.refused[r] else run.result(r, wall) for r, s in enumerate(scenarios)]


class _BatchRun:
    """The state of one batch: its closed loop (law, controller, plants, per-row encoders and links), the
    references and the arrays."""

    def __init__(self, scenarios: list[Scenario]):
        first = scenarios[0]
        self.scenarios, self.rows, self.model = scenarios, len(scenarios), first.model

        def build(name: str, params: dict) -> ControlLaw:
            return make_law(name, first.model, params, first.control_period)
        law = build(first.law_name, first.params).batched(self.rows)
        self.controller = ControllerRun(self.model.joint_names, {**first.params, "control_law": law.name}, build,
                                        law=law, blend_time=0.0, detect=False)
        plants = [s.make_plant() for s in scenarios]
        runs = [LockstepRun(p, safe=s.safe_range()) for p, s in zip(plants, scenarios)]
        self.plants = PlantBatch(plants)
        sensors = {r: s.sensor for r, s in enumerate(scenarios) if s.sensor is not None}
        links = {r: s.link for r, s in enumerate(scenarios) if s.link is not None}
        self.closed = ClosedLoop(self.plants, runs, sensors, links, safe=SafeRange.stack([r.safe for r in runs]))
        self.total = sample_count(first.duration, first.control_period)
        self.t = np.array([ns_to_seconds(k * self.plants.period_ns) for k in range(self.total)])
        refs = [s.trajectory.samples(self.t) for s in scenarios]
        self.ref = [np.stack([r[i] for r in refs]) for i in range(3)]   # q_d, q_d_dot, q_d_ddot: (B, N, n)
        shape = (self.rows, self.total, self.model.n)
        names = ("q", "qd", "q_ref", "tau_cmd", "tau_delivered", *(("q_measured",) if self.closed.measure else ()))
        self.arrays = {k: np.empty(shape) for k in names}
        self.signals: dict[str, np.ndarray] = {}
        self.k = 0

    def act(self, stamp_ns: int, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The law's half of sample :attr:`k` for every row (an :data:`~ftc_ros.run.closed_loop.Act`)."""
        k = self.k
        return self.controller.update_batch(stamp_ns, q, qd, Reference(*(r[:, k] for r in self.ref)))

    def loop(self, progress: Callable[[float], None] | None) -> None:
        """Every sample of every row through the closed loop, as :func:`~ftc_ros.run.simulator.simulate`'s."""
        self.closed.start(time.perf_counter())
        a, every = self.arrays, max(1, self.total // 20)
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):   # a refused row is re-run alone
            for k in range(self.total):
                self.k = k
                sample = self.closed.step(k, self.act, last=k == self.total - 1)
                a["q"][:, k], a["qd"][:, k], a["q_ref"][:, k] = sample.q, sample.qd, self.ref[0][:, k]
                a["tau_cmd"][:, k], a["tau_delivered"][:, k] = sample.tau, sample.delivered
                if sample.measured is not None:
                    a["q_measured"][:, k] = sample.measured
                if self.closed.ended:   # every row refused: each is re-run alone
                    break
                self._record_signals(k)
                if progress and k % every == 0:
                    progress(k / (self.total - 1))
        self.plants.finish()

    def _record_signals(self, k: int) -> None:
        for name, value in self.controller.law.signals().items():
            if name not in self.signals:
                self.signals[name] = np.zeros((self.rows, self.total, *np.shape(value)[1:]))
            self.signals[name][:, k] = value

    def result(self, r: int, wall: float) -> SimResult:
        """Row ``r``'s :class:`SimResult` (wall time: the batch's, shared out)."""
        s = self.scenarios[r]
        arrays = {k: v[r] for k, v in self.arrays.items() if k != "q_measured" or r in self.closed.sensors}
        signals = {k: v[r] for k, v in self.signals.items()}
        onset = min(s.faults.onsets(), default=None)
        found = detector_for(signals, s.model.joint_names, s.params)
        detections = found[1].run(self.t, signals[found[0]]) if found else []
        summary = {**self.closed.runs[r].summary(), "controller_refused": 0, "ended_early": False, "batch": self.rows}
        return SimResult(s.law_name, s.model.joint_names, self.t.copy(), signals=signals, fault_onset=onset,
                         params=dict(s.params), events=[], detections=detections,
                         wall_time_s=wall / self.rows, run=summary,
                         effort_limits=np.asarray(s.model.model.effortLimit, float), **arrays)

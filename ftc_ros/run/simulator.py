"""The paper's experiment in one process: plant + law + reference, sampled every control period.

At each sample t_k = k Ts (k = 0..N-1, t = 0 included): the law maps (t_k, q, q_dot, q_d)
to tau_k, which the plant holds over [t_k, t_k + Ts) while RK4 integrates Eq. 3. The loop is
deterministic: the same scenario gives bit-identical results.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..arm.plant import OnePlant
from ..laws import ControlLaw, make_law
from ..params.events import ParamEvent, Schedule
from ..wire.messages import Reference
from ..wire.timebase import ns_to_seconds
from .closed_loop import ClosedLoop
from .controller_run import ControllerRun
from .plant_run import LockstepRun, PlantRun
from .scenario import Scenario, plant_change, run_end
from .series import RunSeries


@dataclass
class SimResult(RunSeries):
    """Time series of one run; arrays shape (N,) for t and (N, n) per joint unless noted."""

    law: str
    joint_names: list[str]
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_ref: np.ndarray
    tau_cmd: np.ndarray
    tau_delivered: np.ndarray
    q_measured: np.ndarray | None = None   # what the encoders reported (sensor.* on), else None
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    fault_onset: float | None = None
    params: dict = field(default_factory=dict)
    events: list = field(default_factory=list)
    detections: list = field(default_factory=list)
    wall_time_s: float = 0.0
    run: dict = field(default_factory=dict)
    effort_limits: np.ndarray | None = None   # the URDF's, per joint (Nm)

    def verdict(self) -> dict:
        """The one verdict of a run, for tables, studies and tuning alike: ``diverged`` (the safety brake
        held the arm, the controller refused its own output, the run ended early, or the MSE is not
        finite), the peak commanded torque, and how far it went beyond the URDF's effort limits."""
        mse_sum = float(sum(self.metrics()["mse"].values())) if len(self.t) else float("nan")
        why = divergence(self.run, mse_sum)
        tau = np.abs(self.tau_cmd) if len(self.tau_cmd) else np.zeros((1, len(self.joint_names)))
        limits = self.effort_limits if self.effort_limits is not None else np.full(tau.shape[1], np.inf)
        excess = float(np.max(tau / np.where(limits > 0, limits, np.inf)) - 1.0)
        return {"diverged": why is not None, "diverged_reason": why, "mse_sum": mse_sum, "max_torque": float(tau.max()),
                "effort_excess": excess, "over_effort_limit": bool(np.any(tau > limits))}

    def summary(self, source: str = "simulate") -> dict:
        """The run as JSON (the contract's shape: ``control_law``, ``source``, ``duration_s``, ``samples``,
        ``mse``...), its verdict and whether it compares with the paper."""
        verdict = self.verdict()
        return {**super().summary(source), "wall_time_s": self.wall_time_s, "integrator": self.run.get("integrator"),
                "brake_steps": self.run.get("brake_steps", 0), "diverged": verdict["diverged"],
                "diverged_reason": verdict["diverged_reason"],
                **{k: self.run[k] for k in ("saturated_time_s", "peak_demand_nm") if k in self.run}}


def divergence(run: dict, mse_sum: float) -> str | None:
    """Why a run diverged, from its plant's and controller's counts (None: it did not). A locked joint or
    a large tracking error is not divergence: the run went on under control (the benchmark's own
    failure criterion judges tracking)."""
    if run.get("brake_steps", 0) > 0:
        return f"the safety brake held the arm ({run['brake_steps']} control periods)"
    if run.get("controller_refused", 0) > 0:
        return f"the controller refused its own output ({run['controller_refused']} times)"
    if run.get("ended_early"):
        return "the run ended before its duration"
    if not np.isfinite(mse_sum):
        return "the tracking error is not finite"
    return None


def sample_count(duration: float, control_period: float) -> int:
    """Samples at t = 0, Ts, ..., duration (20001 for 20 s at 1 ms)."""
    return int(round(duration / control_period)) + 1


def simulate(scenario: Scenario, law: ControlLaw | None = None,
             progress: Callable[[float], None] | None = None,
             switches: list[tuple[float, str]] = (), blend_time: float = 0.0) -> SimResult:
    """Run ``scenario`` (its law unless ``law`` is given) and return the sampled time series.

    ``switches``: (t, law name) pairs; at the first sample with time >= t the law is switched as
    the controller node does (:class:`~ftc_ros.laws.switching.LawSwitcher`, ``blend_time``).
    """
    if not scenario.duration > 0:
        raise ValueError(f"duration must be > 0 s to simulate, got {scenario.duration:g}")
    if scenario.trajectory is None:
        raise ValueError(f"the scenario has no reference for its {scenario.model.n} joints: give "
                         "trajectory.amplitude (and offset) one value per joint")
    def build(name: str, params: dict) -> ControlLaw:
        return make_law(name, scenario.model, params, scenario.control_period)
    law = law or build(scenario.law_name, scenario.params)
    first_law = law.name
    schedule = Schedule([*scenario.events, *(ParamEvent(t, "/controller", "control_law", name)
                                             for t, name in switches)])
    # the parameters as events change them; a law switch blends over switch_blend_time, as the controller
    # node's does, and a switch of ``switches`` over ``blend_time``
    flat = {**scenario.params, "control_law": first_law, **({"switch_blend_time": blend_time} if switches else {})}
    # detection online, as the controller node diagnoses (started over at a law switch or a detection.* change)
    controller = ControllerRun(scenario.model.joint_names, flat, build, law=law, blend_time=blend_time)
    plant = scenario.make_plant()
    sensor, link = scenario.sensor, scenario.link
    run = LockstepRun(plant, safe=scenario.safe_range())
    measure = sensor is not None or any(e.name.startswith("sensor.") for e in schedule.pending)
    loop = ClosedLoop(OnePlant(plant), [run], {0: sensor} if sensor is not None else {},
                      {0: link} if link is not None else {}, measure=measure)
    end = run_end(scenario.duration, scenario.control_period, scenario.events)   # duration events included
    if not end > 0:
        raise ValueError("an event sets duration to 0 (run until stopped): a run in one process needs an end")
    n, total = plant.n, sample_count(end, scenario.control_period)
    names = ("q", "qd", "q_ref", "tau_cmd", "tau_delivered", *(("q_measured",) if measure else ()))
    arrays = {k: np.empty((total, n)) for k in names}
    t_arr = np.empty(total)
    signals: dict[str, np.ndarray] = {}
    events: list[dict] = []
    act = _Answer(controller)
    started = time.perf_counter()
    loop.start(started)
    every = max(1, total // 20)
    ref_q, ref_qd, ref_qdd = scenario.trajectory.samples(
        np.array([ns_to_seconds(k * plant.period_ns) for k in range(total)]))
    for k in range(total):
        t = ns_to_seconds(plant.time_ns)
        if plant.time_ns >= schedule.next_ns:
            sensor = _apply_events(schedule.due(plant.time_ns), t, flat, scenario, controller, run, sensor, events)
            loop.set_sensor(0, sensor)
        act.ref = Reference(ref_q[k], ref_qd[k], ref_qdd[k])
        sample = loop.step(k, act, last=k == total - 1)
        t_arr[k] = t
        arrays["q"][k], arrays["qd"][k], arrays["q_ref"][k] = sample.q[0], sample.qd[0], act.ref.q
        arrays["tau_cmd"][k], arrays["tau_delivered"][k] = sample.tau[0], sample.delivered[0]
        if measure:
            arrays["q_measured"][k] = sample.measured[0]
        if loop.ended:   # the state is kept, no command went out: the run ends here
            total = k + 1
            break
        for name, value in controller.law.signals().items():
            held = signals.get(name)
            if held is not None and held.shape[1:] == np.shape(value):
                held[k] = value
            else:
                store(signals, name, k, total, value)
        if progress and k % every == 0:
            progress(k / (total - 1))
    if total < len(t_arr):   # the controller refused its own output twice: the run ended at that state
        t_arr, arrays = t_arr[:total], {key: a[:total] for key, a in arrays.items()}
        signals = {key: a[:total] for key, a in signals.items()}
    onset = min(scenario.faults.onsets(), default=None)
    summary = {**run.summary(), "controller_refused": controller.refused_outputs,
               "ended_early": total < sample_count(end, scenario.control_period)}
    return SimResult(first_law, scenario.model.joint_names, t_arr, signals=signals, fault_onset=onset,
                     params=dict(scenario.params), events=events, detections=act.detections,
                     wall_time_s=time.perf_counter() - started, run=summary,
                     effort_limits=np.asarray(scenario.model.model.effortLimit, float), **arrays)



class _Answer:
    """The controller's half of a period of one run (an :data:`~ftc_ros.run.closed_loop.Act`): its answer
    to the state seen for the reference :attr:`ref`; a refusal is answered again once, as the plant
    node re-sends the state and the reset law answers it; refused twice, the row did not answer (over
    ROS the loop would stand still there). Collects the detections the controller makes online."""

    def __init__(self, controller: ControllerRun):
        self.controller, self.ref = controller, None
        self.detections: list[dict] = []

    def __call__(self, stamp_ns: int, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray | bool]:
        out = self.controller.update(stamp_ns, q[0], qd[0], self.ref)
        if out.refused:
            out = self.controller.update(stamp_ns, q[0], qd[0], self.ref)
        self.detections += out.detections
        if out.refused is not None:
            return np.full(q.shape, np.nan), np.zeros(1, bool)
        return out.tau[None], True


def store(signals: dict[str, np.ndarray], name: str, k: int, total: int, value) -> None:
    """Row ``k`` of a signal's (total, ...) array. A signal whose shape changes while running (an NN
    of another ``order`` set by an event) grows to the larger shape; what a row does not fill is NaN."""
    shape = np.shape(value)
    held = signals.get(name)
    if held is None:
        signals[name] = held = np.zeros((total, *shape))
    elif held.shape[1:] != shape:
        if len(shape) != held.ndim - 1:
            raise ValueError(f"signal {name} changed its number of dimensions while running")
        grown = np.full((total, *np.maximum(held.shape[1:], shape)), np.nan)
        grown[(slice(None), *(slice(0, s) for s in held.shape[1:]))] = held
        signals[name] = held = grown
    if held.shape[1:] == shape:
        held[k] = value
    else:
        held[k] = np.nan
        held[(k, *(slice(0, s) for s in shape))] = value


def _apply_events(due: list[ParamEvent], t: float, flat: dict, scenario: Scenario, controller: ControllerRun,
                  run: PlantRun, sensor, log: list[dict]):
    """Scheduled changes of this period, as the nodes apply them (:mod:`ftc_ros.params.events`): the
    controller's through :meth:`ControllerRun.change`, the plant's through
    :func:`~ftc_ros.run.scenario.plant_change`; returns the encoder model from now on."""
    for node in ("/plant", "/controller"):
        names = {e.name for e in due if e.node == node}
        if not names:
            continue
        for e in due:
            if e.node == node:
                flat[e.name] = e.value
                log.append({"t": t, "node": node, "name": e.name, "value": e.value})
        if node == "/plant":
            sensor = plant_change(flat, names, scenario.model, t).apply(run.plant, sensor, run)
        else:
            controller.change(flat, names)
    return sensor

"""The run's configuration as flat ROS-style parameters, and the core objects built from them.

A parameter file in ROS 2 format (``/**: ros__parameters: ...``, optionally per-node sections)
is flattened to ``{"fault.rho.amplitude": 0.5, ...}``, exactly the names the nodes declare.
The same functions turn those names into a fault, an uncertainty, a trajectory and a plant for
``ftc-ros simulate`` and for the nodes, so both run one configuration the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..arm.faults import FAULT_KINDS, ActuatorFault, FaultError, FaultSet, JointLock, Signal, joint_index
from ..arm.model import RobotModel
from ..arm.plant import Plant
from ..arm.resources import default_params_file, robot_urdf
from ..arm.sensors import SensorModel, sensor_from_params
from ..arm.trajectory import CosineTrajectory
from ..arm.uncertainty import Uncertainty
from ..params.rules import ParamError
from ..wire import yamlio
from ..wire.timebase import seconds_to_ns
from .events import EventError, ParamEvent, parse_events
from .link import LockstepLink, link_from_params
from .plant_run import PlantRun, SafeRange

SIGNAL_KEYS = ("form", "offset", "amplitude", "omega", "phase", "time_origin", "ramp_time")


def flatten(tree: dict, prefix: str = "") -> dict[str, Any]:
    """Nested mapping -> ``{"a.b.c": leaf}``."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


#: The nodes of a run whose sections of a parameter file ``ftc-ros simulate`` applies (in this
#: order over ``/**``: a name in two sections takes the later one's value, the plant's last).
RUN_NODES = ("link", "trajectory", "controller", "plant")


def params_file_sections(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """A ROS 2 parameter file's sections, flat: ``{"/**": {...}, "/plant": {...}}`` (a node's section
    named with or without its slash). Strict YAML (:mod:`ftc_ros.wire.yamlio`): no aliases, at most
    10 MB, every error one line."""
    path = Path(path) if path else default_params_file()
    doc = yamlio.read_file(path, "parameter file") or {}
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: not a ROS 2 parameter file (top level must be a mapping of node names)")
    sections: dict[str, dict[str, Any]] = {}
    for section, body in doc.items():
        if not isinstance(body, dict) or "ros__parameters" not in body:
            raise ValueError(f"{path}: section {section!r} has no 'ros__parameters'")
        params = body["ros__parameters"] or {}
        if not isinstance(params, dict):
            raise ValueError(f"{path}: section {section!r}: ros__parameters must be a mapping of names")
        name = str(section) if str(section).startswith("/") else "/" + str(section)
        sections.setdefault(name, {}).update(flatten(params))
    return sections


def load_params_file(path: str | Path | None = None, node: str | None = None) -> dict[str, Any]:
    """Flat parameters of a ROS 2 parameter file as ROS applies them: ``/**`` first, then the node's
    own section (it wins). For ``node`` None (a run in one process): ``/**``, then the sections of
    :data:`RUN_NODES`."""
    sections = params_file_sections(path)
    flat = dict(sections.get("/**", {}))
    for name in ([node] if node else RUN_NODES):
        flat.update(sections.get("/" + name.strip("/"), {}))
    return flat


def signal_from_params(flat: dict[str, Any], prefix: str) -> Signal:
    """A :class:`Signal` from ``prefix.form``, ``prefix.offset``, ... (missing keys: defaults)."""
    kwargs = {k: flat[f"{prefix}.{k}"] for k in SIGNAL_KEYS if f"{prefix}.{k}" in flat}
    for k in ("offset", "amplitude", "omega", "phase", "ramp_time"):
        if k in kwargs:
            if isinstance(kwargs[k], bool) or not isinstance(kwargs[k], (int, float)):
                raise ParamError(f"{prefix}.{k}", kwargs[k], "a number")
            kwargs[k] = float(kwargs[k])
    try:
        return Signal(**kwargs)
    except FaultError as exc:
        raise FaultError(f"parameters {prefix}.*: {exc}") from None


#: The fault slots of /plant: Eq. 2's fault (``fault.*``) and a second one on another joint (``fault2.*``,
#: not in the paper: two simultaneous faults).
FAULT_SLOTS = ("fault", "fault2")


def fault_from_params(flat: dict[str, Any], joint_names: list[str], now: float = 0.0) -> FaultSet:
    """The ``fault.*`` and ``fault2.*`` parameters as a :class:`FaultSet` (a slot whose ``enabled`` is
    false adds nothing; at most one fault per joint).

    ``<slot>.onset_mode``: ``absolute`` (default) or ``relative`` (onset = now + <slot>.onset).
    Each description is validated even when disabled, so a bad value is refused when it is set.
    """
    faults, locks = [], []
    for slot in FAULT_SLOTS:
        fault, lock = _slot(flat, slot, joint_names, now)
        faults += [fault] if fault is not None else []
        locks += [lock] if lock is not None else []
    try:
        return FaultSet(faults, n=len(joint_names), locks=locks)
    except FaultError as exc:
        raise FaultError(f"fault and fault2: {exc}") from None


def _slot(flat: dict[str, Any], slot: str, joint_names: list[str], now: float):
    """One slot's (actuator fault, lock): each None unless the slot is enabled as that kind."""
    mode = flat.get(f"{slot}.onset_mode", "absolute")
    if mode not in ("absolute", "relative"):
        raise ParamError(f"{slot}.onset_mode", mode, "one of absolute, relative")
    raw_onset = flat.get(f"{slot}.onset", 0.0)
    if isinstance(raw_onset, bool) or not isinstance(raw_onset, (int, float)):
        raise ParamError(f"{slot}.onset", raw_onset, "a number")
    onset = float(raw_onset) + (now if mode == "relative" else 0.0)
    enabled = bool(flat.get(f"{slot}.enabled", False))
    raw_joint = flat.get(f"{slot}.joint", joint_names[0] if slot == "fault" else "")
    if raw_joint == "":   # fault2's default: no joint named, allowed only while the slot is off
        if enabled:
            raise ParamError(f"{slot}.joint", raw_joint, f"a joint of {joint_names} when {slot}.enabled is true")
        raw_joint = joint_names[0]
    joint = joint_index(raw_joint, joint_names)
    kind = flat.get(f"{slot}.kind", "actuator")
    if kind not in FAULT_KINDS:
        raise ParamError(f"{slot}.kind", kind, "one of " + ", ".join(FAULT_KINDS))
    rho, bias = signal_from_params(flat, f"{slot}.rho"), signal_from_params(flat, f"{slot}.bias")
    try:
        fault = ActuatorFault(joint=joint, onset=onset, rho=rho, bias=bias)
    except FaultError as exc:
        raise FaultError(f"{slot}.rho (form {rho.form}, offset {rho.offset:g}, amplitude {rho.amplitude:g}) "
                         f"is not allowed: {exc}") from None
    if not enabled:
        return None, None
    if kind == "locked":   # a brake holds the joint from the onset; rho and bias do not apply
        return None, JointLock(joint, onset)
    return fault, None


def uncertainty_from_params(flat: dict[str, Any], n: int) -> Uncertainty | None:
    """Eq. 46 from ``uncertainty.*`` (None when disabled)."""
    coefficients = [per_joint(flat, f"uncertainty.{k}", n, 0.0) for k in ("coulomb", "viscous")]
    if not flat.get("uncertainty.enabled", False):
        return None
    return Uncertainty(*coefficients)


def saturation_from_params(flat: dict[str, Any], model: RobotModel) -> np.ndarray | None:
    """The effort limits the delivered torque saturates at (``actuator.saturate``), or None.

    ``actuator.effort_limits``: one value per joint or one for all; 0 (the default) is the URDF's limit.
    """
    raw = flat.get("actuator.effort_limits") or [0.0]   # checked switched on or not
    given = per_joint({"actuator.effort_limits": raw}, "actuator.effort_limits", model.n)
    if np.any(given < 0):
        raise ParamError("actuator.effort_limits", list(raw), ">= 0 Nm per joint (0: the URDF's)")
    if not flat.get("actuator.saturate", False):
        return None
    urdf = np.asarray(model.model.effortLimit, float)
    limits = np.where(given > 0, given, urdf)
    if not np.all(limits > 0):
        raise ValueError(f"actuator.saturate: the URDF gives no effort limit for joint(s) "
                         f"{[model.joint_names[i] for i in np.flatnonzero(limits <= 0)]}; set actuator.effort_limits")
    return limits


def per_joint(flat: dict[str, Any], name: str, n: int, default: float | None = None) -> np.ndarray:
    """A finite per-joint vector parameter, shape (n,); one value is broadcast to every joint."""
    raw = flat.get(name, [default] * n if default is not None else None)
    try:
        arr = np.atleast_1d(np.asarray(raw, dtype=float))
    except (TypeError, ValueError):
        raise ParamError(name, raw, "numbers") from None
    if arr.size == 1:
        arr = np.full(n, arr[0])
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ParamError(name, raw, f"{n} finite numbers (one per joint) or 1")
    return arr


def trajectory_from_params(flat: dict[str, Any], n: int) -> CosineTrajectory:
    """Eq. 45-shaped reference from ``trajectory.*``."""
    flat = {"trajectory.amplitude": CosineTrajectory.paper().amplitude.tolist(), **flat}
    amp = per_joint(flat, "trajectory.amplitude", n)
    offset = None if flat.get("trajectory.offset") is None else per_joint(flat, "trajectory.offset", n)
    omega = flat.get("trajectory.omega", 0.5)
    if isinstance(omega, bool) or not isinstance(omega, (int, float)) or not math.isfinite(omega):
        raise ParamError("trajectory.omega", omega, "a finite number")
    return CosineTrajectory(amp, omega=float(omega), offset=offset)


@dataclass
class Scenario:
    """Everything a run needs; build it with :meth:`from_params`."""

    params: dict[str, Any]
    model: RobotModel
    law_name: str
    duration: float
    control_period: float
    integration_step: float
    faults: FaultSet = field(default_factory=FaultSet)
    uncertainty: Uncertainty | None = None
    trajectory: CosineTrajectory | None = None
    q0: np.ndarray | None = None
    sensor: SensorModel | None = None
    link: LockstepLink | None = None
    events: list[ParamEvent] = field(default_factory=list)

    @classmethod
    def from_params(cls, flat: dict[str, Any], model: RobotModel | None = None,
                    event_node: str | None = None) -> Scenario:
        """The run ``flat`` describes; its ``events`` are checked (``event_node``: only that node's
        values, as a node that holds only its own parameters checks them)."""
        model = model or RobotModel(robot_urdf(flat.get("robot_description_file")))
        n = model.n
        q0 = np.asarray(flat.get("initial_positions", [0.0] * n), float)
        if q0.shape != (n,):
            raise ValueError(f"initial_positions needs {n} values, got {q0.size}")
        return cls(
            params=dict(flat), model=model,
            law_name=str(flat.get("control_law", "nn_stsmc")),
            duration=float(flat.get("duration", 20.0)),
            control_period=float(flat.get("control_period", 1e-3)),
            integration_step=float(flat.get("integration_step", 1e-4)),
            faults=fault_from_params(flat, model.joint_names),
            uncertainty=uncertainty_from_params(flat, n),
            # the plant needs none (it declares no trajectory.*): the paper's reference fits only 3 joints
            trajectory=(trajectory_from_params(flat, n) if n == 3 or "trajectory.amplitude" in flat else None),
            q0=q0,
            sensor=sensor_from_params(flat, model.joint_names),
            link=link_from_params(flat),
            events=events_from_params(flat, model, event_node),
        )

    @classmethod
    def paper(cls, law: str = "nn_stsmc", params_file: str | Path | None = None, **overrides) -> Scenario:
        """The paper's scenario from ``config/paper.yaml`` (or ``params_file``), with overrides."""
        flat = load_params_file(params_file)
        flat["control_law"] = law
        flat.update(overrides)
        return cls.from_params(flat)

    def safe_range(self) -> SafeRange:
        """The safety brake's sane range for this arm: its URDF limits widened by ``safety.*``."""
        return safe_range_from(self.params, self.model)

    def make_plant(self) -> Plant:
        """The plant of this scenario (its engine, faults, uncertainty, q(0) and saturation)."""
        plant = Plant(self.model, self.faults, self.uncertainty, self.control_period, self.integration_step,
                      q0=self.q0, engine=str(self.params.get("engine", "pinocchio")),
                      mjcf_path=self.params.get("mjcf_file") or None,
                      payload_scale=float(self.params.get("payload_scale", 1.0)))
        plant.set_saturation(saturation_from_params(self.params, self.model))
        return plant


def safe_range_from(flat: dict[str, Any], model: RobotModel) -> SafeRange:
    """The safety brake's sane range: the URDF's limits widened by ``safety.position_margin`` (rad) and
    ``safety.velocity_factor``."""
    m = model.model
    return SafeRange.from_limits(m.lowerPositionLimit, m.upperPositionLimit, m.velocityLimit,
                                 float(flat.get("safety.position_margin", SafeRange.POSITION_MARGIN)),
                                 float(flat.get("safety.velocity_factor", SafeRange.VELOCITY_FACTOR)))


@dataclass
class PlantChange:
    """What a change of /plant parameters does to a running plant (:func:`plant_change`)."""

    names: set[str]
    faults: FaultSet
    uncertainty: Uncertainty | None
    saturation: np.ndarray | None
    sensor: SensorModel | None
    safe: SafeRange | None = None   # a new sane range for the safety brake (safety.* changed)

    def apply(self, plant: Plant, sensor: SensorModel | None, run: PlantRun | None = None) -> SensorModel | None:
        """Put the change into ``plant`` (and the safety brake's range into ``run``); returns the encoder model
        from now on (``sensor`` if untouched)."""
        if self.safe is not None and run is not None:
            run.safe = self.safe
        if any(n.startswith("actuator.") for n in self.names):
            plant.set_saturation(self.saturation)
        if any(n.startswith(("fault.", "fault2.", "uncertainty.")) for n in self.names):
            plant.faults = self.faults
            plant.set_uncertainty(self.uncertainty)
        if any(n.startswith("sensor.") for n in self.names):
            return self.sensor
        return sensor


def plant_change(flat: dict[str, Any], names: set[str], model: RobotModel, now: float) -> PlantChange:
    """Check a change of /plant parameters (``flat``: every value after it; ``names``: what changed)
    and build what it describes, raising ValueError with the reason; the plant node and ``simulate``
    both apply it with :meth:`PlantChange.apply`."""
    from ..params.schema import check_plant  # the schema builds core objects through this module
    faults, uncertainty = check_plant(flat, model.joint_names, names, now=now)
    return PlantChange(set(names), faults, uncertainty, saturation_from_params(flat, model),
                       sensor_from_params(flat, model.joint_names) if any(n.startswith("sensor.") for n in names)
                       else None,
                       safe_range_from(flat, model) if any(n.startswith("safety.") for n in names) else None)


def run_end(duration: float, period: float, events: list[ParamEvent]) -> float:
    """Where a run ends (s of sim time; 0: when stopped), with the plant's ``duration`` changes among
    ``events``: each applies at the first control period at or after its time, and a duration already
    passed there ends the run after that period (as :meth:`PlantRun.set_duration` does on /plant)."""
    end, p = seconds_to_ns(duration), seconds_to_ns(period)
    for e in sorted(events, key=lambda e: e.t):
        if e.node != "/plant" or e.name != "duration":
            continue
        applied = -(-seconds_to_ns(e.t) // p) * p
        if end > 0 and applied >= end:   # the run is over before it
            break
        new = seconds_to_ns(float(e.value))
        end = max(new, applied + p) if new > 0 else 0
    return end / 1e9


def events_from_params(flat: dict[str, Any], model: RobotModel, node: str | None = None) -> list[ParamEvent]:
    """The scheduled changes of ``events`` (``T:NODE:NAME=VALUE`` strings), checked before the run:
    names, types, and every value against its node's rules as it would be when applied (in time
    order, each on top of the ones before). ``node``: only that node's values (a node checks its own)."""
    from ..params.schema import check_controller, check_events
    events = parse_events([e for e in flat.get("events", []) or [] if e])
    check_events(events)
    period = float(flat.get("control_period", 0.001))
    duration = run_end(float(flat.get("duration", 0.0) or 0.0), period, events)
    for e in events:   # the last control period starts at duration - Ts: a later event would never happen
        if duration > 0 and seconds_to_ns(e.t) > seconds_to_ns(duration) - seconds_to_ns(period):
            raise EventError(f"--event {e.text()}: the run ends at t = {duration:g} s (its last control period "
                             f"starts at {duration - period:g} s), so this change would never happen")
    merged = dict(flat)
    for e in events:
        if node is not None and e.node != node:
            continue
        merged[e.name] = e.value
        try:
            if e.node == "/plant":
                plant_change(merged, {e.name}, model, now=e.t)
            elif e.node == "/controller":
                check_controller(merged, model.n, {e.name})
        except ValueError as exc:
            raise EventError(f"--event {e.text()}: {exc}") from None
    return events

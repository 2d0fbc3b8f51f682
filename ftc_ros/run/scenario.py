"""The run's configuration as flat ROS-style parameters, and the core objects built from them.

A parameter file in ROS 2 format (``/**: ros__parameters: ...``, optionally per-node sections)
is flattened to ``{"fault.rho.amplitude": 0.5, ...}``, exactly the names the nodes declare.
The same functions turn those names into a fault, an uncertainty, a trajectory and a plant for
``ftc-ros simulate`` and for the nodes, so both run one configuration the same way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..arm.faults import FaultSet
from ..arm.model import RobotModel
from ..arm.plant import Plant
from ..arm.resources import robot_urdf
from ..arm.sensors import SensorModel, sensor_from_params
from ..arm.trajectory import CosineTrajectory
from ..arm.uncertainty import Uncertainty
from ..params.events import ParamEvent, parse_events
from ..params.files import load_params_file
from ..params.objects import fault_from_params, saturation_from_params, trajectory_from_params, uncertainty_from_params
from ..params.records import ControllerParams, LinkParams, PlantParams, TrajectoryParams
from ..params.schema import URDF, check_controller, check_events, check_plant
from ..rules import EventError
from ..wire.timebase import seconds_to_ns
from .link import LockstepLink, link_from_params
from .plant_run import PlantRun, SafeRange


@dataclass
class Scenario:
    """Everything a run needs; build it with :meth:`from_params`."""

    params: dict[str, Any]
    model: RobotModel
    plant_params: PlantParams
    controller_params: ControllerParams | None = None
    trajectory_params: TrajectoryParams | None = None
    faults: FaultSet = field(default_factory=FaultSet)
    uncertainty: Uncertainty | None = None
    trajectory: CosineTrajectory | None = None
    q0: np.ndarray | None = None
    sensor: SensorModel | None = None
    link: LockstepLink | None = None
    events: list[ParamEvent] = field(default_factory=list)

    @property
    def law_name(self) -> str:
        """The control law the run starts with (``control_law``; empty for the plant's own scenario)."""
        return self.controller_params.control_law if self.controller_params else ""

    @property
    def duration(self) -> float:
        return self.plant_params.duration

    @property
    def control_period(self) -> float:
        return self.plant_params.control_period

    @property
    def integration_step(self) -> float:
        return self.plant_params.integration_step

    @classmethod
    def from_params(cls, flat: dict[str, Any], model: RobotModel | None = None,
                    event_node: str | None = None) -> Scenario:
        """The run ``flat`` describes, every node's values checked as its node checks them (its records:
        :mod:`ftc_ros.params.records`), its ``events`` too. ``event_node``: the scenario of that node alone
        (the plant node's: only /plant's values and events, as a node that holds only its own checks them)."""
        urdf = flat["robot_description_file"] if "robot_description_file" in flat else URDF.default
        model = model or RobotModel(robot_urdf(urdf))
        joints, n = model.joint_names, model.n
        plant = PlantParams.build(flat, joints)
        controller = ControllerParams.build(flat, joints) if event_node in (None, "/controller") else None
        # the plant declares no trajectory.*: the paper's reference (the packaged default) fits only 3 joints
        wants_reference = event_node is None and (n == 3 or "trajectory.amplitude" in flat)
        reference = TrajectoryParams.build(flat, joints) if wants_reference else None
        link = LinkParams.build(flat) if event_node is None else None
        params = {**flat, **plant.flat()}
        for record in (controller, reference, link):
            params.update(record.flat() if record is not None else {})
        return cls(
            params=params, model=model, plant_params=plant, controller_params=controller,
            trajectory_params=reference,
            faults=fault_from_params(params, joints),
            uncertainty=uncertainty_from_params(params, n),
            trajectory=trajectory_from_params(params, n) if reference is not None else None,
            q0=np.asarray(plant.initial_positions, float),
            sensor=sensor_from_params(params, joints),
            link=link_from_params(params),
            events=events_from_params(params, model, event_node),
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
        p = self.plant_params
        plant = Plant(self.model, self.faults, self.uncertainty, self.control_period, self.integration_step,
                      q0=self.q0, engine=p.engine, mjcf_path=p.mjcf_file or None, payload_scale=p.payload_scale)
        plant.set_saturation(saturation_from_params(self.params, self.model))
        return plant


def safe_range_from(flat: dict[str, Any], model: RobotModel) -> SafeRange:
    """The safety brake's sane range: the URDF's limits widened by ``safety.position_margin`` (rad) and
    ``safety.velocity_factor``."""
    m = model.model
    return SafeRange.from_limits(m.lowerPositionLimit, m.upperPositionLimit, m.velocityLimit,
                                 float(flat["safety.position_margin"]), float(flat["safety.velocity_factor"]))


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
            run.set_safe_range(self.safe)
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
    events = parse_events([e for e in flat["events"] if e])
    check_events(events)
    period = float(flat["control_period"])
    # the run's end is the plant's: a node that does not hold its duration (the controller) checks no end
    duration = run_end(float(flat["duration"]) if "duration" in flat else 0.0, period, events)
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

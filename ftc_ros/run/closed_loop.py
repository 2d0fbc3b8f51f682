"""The closed loop in one process: one control period of encoders, link, law, plant and safety brake,
written once for B rows at once.

At sample t_k = k Ts each row's law sees the state through the row's encoders (``sensor.*``,
:class:`~ftc_ros.arm.sensors.SensorModel`) and then its link (``link.*``,
:class:`~ftc_ros.run.link.LockstepLink`); the torque the law gives goes back through the link to the
plant, which holds it over [t_k, t_k + Ts) (Eq. 2 and Eq. 3, RK4); a period that leaves the sane
range is undone by :func:`~ftc_ros.run.plant_run.safety_brake`.

Two drivers in one process: :func:`~ftc_ros.run.simulator.simulate` with one row (the plant as
:class:`~ftc_ros.arm.plant.OnePlant`: any engine, scheduled events, law switches, the controller's
refusals) and :func:`~ftc_ros.run.batch.simulate_batch` with B rows (:class:`~ftc_ros.arm.plant.PlantBatch`).
Over ROS the same two halves run in two processes: the plant node's :class:`~ftc_ros.run.plant_run.PlantRun`
(the plant's step and this brake) and the controller node's :class:`~ftc_ros.run.controller_run.ControllerRun`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, Protocol

import numpy as np

from ..wire.messages import Command
from ..wire.timebase import ns_to_seconds
from .plant_run import PlantRun, Rows, SafeRange, safety_brake

#: The sender a run in one process follows (a command's default ``source``).
IN_PROCESS = Command(0, np.zeros(0)).source

#: The law's half of a period: (stamp in ns, q seen, q_dot seen), each (B, n) -> (torque (B, n),
#: which rows answered: (B,) bools, or True for all); a row that did not answer is finished by its driver.
Act = Callable[[int, np.ndarray, np.ndarray], tuple[np.ndarray, "np.ndarray | bool"]]


class Encoders(Protocol):
    """A row's encoder model (:class:`~ftc_ros.arm.sensors.SensorModel`)."""

    def reset(self) -> None: ...

    def measure(self, k: int, t: float, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


class Link(Protocol):
    """A row's lockstep link (:class:`~ftc_ros.run.link.LockstepLink`)."""

    def reset(self) -> None: ...

    def state(self, k: int, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def command(self, k: int, tau: np.ndarray) -> np.ndarray: ...


class Sample(NamedTuple):
    """One sample of every row, (B, n): the true state, what the encoders read (None: not recorded), the
    law's torque and the torque the actuators delivered over the period."""

    q: np.ndarray
    qd: np.ndarray
    measured: np.ndarray | None
    tau: np.ndarray
    delivered: np.ndarray


class ClosedLoop:
    """B rows of plant + law in one process, stepped one control period at a time (:meth:`step`).

    ``sensors``, ``links``: each row's own devices by row index (rows without one see the truth);
    ``measure``: record what the encoders read for every row even where none is on (a run whose
    events may switch them on); ``safe``: the brake's range of every row, (B, n) (default: the one
    run's own, which events may change).
    """

    def __init__(self, plants: Rows, runs: list[PlantRun], sensors: dict[int, Encoders] | None = None,
                 links: dict[int, Link] | None = None, measure: bool = False, safe: SafeRange | None = None):
        self.plants, self.runs, self.safe = plants, runs, safe
        self.sensors, self.links = dict(sensors or {}), dict(links or {})
        self.measure = measure or bool(self.sensors)
        self.refused = np.zeros(plants.rows, bool)
        self._refusals = False   # whether any row refused (the common case, none, costs no array work)
        for device in (*self.sensors.values(), *self.links.values()):
            device.reset()

    def start(self, wall: float) -> None:
        """Every row's run starts at ``wall``, following this loop's commands."""
        for run in self.runs:
            run.driven(IN_PROCESS, wall)

    def set_sensor(self, row: int, sensor: Encoders | None) -> None:
        """Row ``row``'s encoders from the next sample on (a ``sensor.*`` change; None: the truth)."""
        if sensor is None:
            self.sensors.pop(row, None)
        else:
            self.sensors[row] = sensor

    @property
    def ended(self) -> bool:
        """No row answered: nothing more can go out (over ROS the loop would stand still)."""
        return self._refusals and bool(self.refused.all())

    def step(self, k: int, act: Act, last: bool = False) -> Sample:
        """Sample ``k``: the law's torque for what each row sees, through the link to the plant, one period
        (none on the ``last`` sample: its delivered torque only) and the brake. A row that did not answer
        gets no torque from then on; when none answered, nothing is stepped (:attr:`ended`)."""
        plants = self.plants
        t = ns_to_seconds(plants.time_ns)
        q, qd = plants.q.copy(), plants.qd.copy()
        q_seen, qd_seen, measured = self.seen(k, t, q, qd)
        tau, answered = act(plants.time_ns, q_seen, qd_seen)
        if answered is not True and not answered.all():
            self.refused |= ~answered
            self._refusals = True
        if self.ended:
            return Sample(q, qd, measured, tau, np.zeros_like(q))
        sent = self.commands(k, np.where(self.refused[:, None], 0.0, tau) if self._refusals else tau)
        if last:
            delivered = plants.delivered(t, sent)
        else:
            delivered = plants.advance(sent)
            safety_brake(plants, self.runs, q, sent, self.safe)
        return Sample(q, qd, measured, tau, delivered)

    def seen(self, k: int, t: float, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """The state each row's law sees (its encoders, then its link; the truth where neither is on) and
        what the encoders read (None unless recorded)."""
        if not self.sensors and not self.links:
            return q, qd, (q.copy() if self.measure else None)
        q_seen, qd_seen = q.copy(), qd.copy()
        for r, sensor in self.sensors.items():
            q_seen[r], qd_seen[r] = sensor.measure(k, t, q[r], qd[r])
        measured = q_seen.copy() if self.measure else None
        for r, link in self.links.items():
            q_seen[r], qd_seen[r] = link.state(k, q_seen[r], qd_seen[r])
        return q_seen, qd_seen, measured

    def commands(self, k: int, tau: np.ndarray) -> np.ndarray:
        """The torque each plant gets, as its row's link delivers it."""
        if not self.links:
            return tau
        sent = tau.copy()
        for r, link in self.links.items():
            sent[r] = link.command(k, tau[r])
        return sent

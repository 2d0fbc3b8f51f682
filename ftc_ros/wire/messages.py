"""Message contents without ROS: joints matched by name, commands checked, /reference samples kept.

Fed by the CDR decoders of :mod:`ftc_ros.wire.cdr`, so that the nodes and the bag reader share one
decoder of each message kind.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..arm.trajectory import Reference


class CommandError(ValueError):
    """A /joint_commands message that cannot be applied, with the reason."""


def order_by_name(names: Sequence[str], values, expected: Sequence[str]) -> np.ndarray | None:
    """``values`` (paired with ``names``) reordered to ``expected``; None if the names differ."""
    if len(names) != len(expected) or len(values) != len(expected) or set(names) != set(expected):
        return None
    if list(names) == list(expected):
        return np.asarray(values, dtype=float)
    index = {n: i for i, n in enumerate(names)}
    return np.asarray([values[index[n]] for n in expected], dtype=float)


@dataclass(frozen=True)
class Command:
    """A torque command answering the state stamped ``stamp_ns``; ``source`` names its sender.

    ``source`` is the command's ``header.frame_id``: the controller node writes its own
    identity there, so the plant can follow one controller when several publish.
    """

    stamp_ns: int
    tau: np.ndarray
    source: str = ""


def command_from(stamp: int, names: Sequence[str], effort, expected: Sequence[str], source: str = "") -> Command:
    """A checked :class:`Command` in ``expected`` joint order; raises :class:`CommandError`."""
    tau = order_by_name(names, effort, expected)
    if tau is None:
        raise CommandError(f"names {list(names)} with {len(effort)} efforts; "
                           f"expected one effort for each of {list(expected)}")
    if not np.all(np.isfinite(tau)):
        raise CommandError(f"non-finite effort {tau.tolist()}")
    if stamp < 0:
        raise CommandError(f"negative stamp {stamp} ns")
    return Command(int(stamp), tau, source)


class ReferenceBook:
    """Reference samples (q_d, q_d_dot, q_d_ddot of Eq. 45) by absolute time, from /reference windows.

    A window (:class:`~ftc_ros.wire.cdr.TrajectoryView`) holds the samples at t0 + time_from_start;
    they are reordered to ``joint_names`` once per window and looked up by the state's stamp.
    Samples older than ``keep_ns`` before a new window's start are dropped.
    """

    def __init__(self, joint_names: Sequence[str], keep_ns: int = 2_000_000_000):
        self.joint_names, self.keep_ns = list(joint_names), keep_ns
        self._index: dict[int, tuple[tuple[np.ndarray, np.ndarray, np.ndarray], int]] = {}

    def __len__(self) -> int:
        return len(self._index)

    def add(self, window) -> None:
        """Add a window; raises ValueError (with the reason) for other joints or non-finite samples."""
        names = list(window.joint_names)
        if sorted(names) != sorted(self.joint_names) or len(names) != len(self.joint_names):
            raise ValueError(f"/reference joints {names} do not match {self.joint_names}")
        order = [names.index(j) for j in self.joint_names]
        arrays = tuple(np.ascontiguousarray(a[:, order], dtype=float)
                       for a in (window.positions, window.velocities, window.accelerations))
        if not all(np.isfinite(a).all() for a in arrays):
            raise ValueError("/reference samples must be finite")
        for i, ns in enumerate((window.stamp_ns + window.time_from_start_ns).tolist()):
            self._index[ns] = (arrays, i)
        if len(self._index) > 4096:   # here, not in at(): a window comes at 5-10 Hz, a state at 1 kHz
            for old in [k for k in self._index if k < window.stamp_ns - self.keep_ns]:
                del self._index[old]

    def at(self, ns: int):
        """The :class:`~ftc_ros.arm.trajectory.Reference` at ``ns``, or None if no window holds it."""
        hit = self._index.get(ns)
        if hit is None:
            return None
        (q, qd, qdd), i = hit
        return Reference(q[i], qd[i], qdd[i])

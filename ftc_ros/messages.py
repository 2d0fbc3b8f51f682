"""Message contents without ROS: joints matched by name, commands checked, /reference decoded.

Duck-typed on the fields of the ROS messages, so that the nodes (rclpy messages, the fast CDR
view) and the bag reader (``mcap_ros2`` decoded messages) share one decoder of each.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from .timebase import stamp_ns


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


@dataclass(frozen=True)
class ReferenceSample:
    """One /reference point at absolute time ``t_ns``, arrays in the message's joint order."""

    t_ns: int
    joint_names: list[str]
    positions: list[float]
    velocities: list[float]
    accelerations: list[float]


def reference_samples(msg) -> Iterator[ReferenceSample]:
    """The points of a trajectory_msgs/JointTrajectory window at their absolute times.

    A window's ``header.stamp`` is t0; each point's time is t0 + ``time_from_start``.
    """
    base = stamp_ns(msg.header.stamp)
    names = list(msg.joint_names)
    for p in msg.points:
        yield ReferenceSample(base + stamp_ns(p.time_from_start), names, list(p.positions),
                              list(p.velocities), list(p.accelerations))

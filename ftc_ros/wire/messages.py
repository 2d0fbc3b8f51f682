"""Message contents without ROS: joints matched by name, commands checked, /reference samples kept.

Fed by the CDR decoders of :mod:`ftc_ros.wire.cdr`, so that the nodes and the bag reader share one
decoder of each message kind.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..rules import ParamError


@dataclass(frozen=True)
class Reference:
    """One sample of the reference: positions, velocities, accelerations, shape (n,) each."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray



class CommandError(ValueError):
    """A /joint_commands message that cannot be applied, with the reason."""


#: ``command_interface`` values: today's stamped JointState, or ros2_control's effort controller.
INTERFACES = ("joint_state", "ros2_control")
DEFAULT_TOPICS = {"joint_state": "/joint_commands", "ros2_control": "/effort_controller/commands"}


@dataclass(frozen=True)
class CommandInterface:
    """How torque commands travel (``command_interface``, ``command_topic``, ``joints``).

    ``joint_state``: ``sensor_msgs/JointState`` on ``/joint_commands``, ``effort`` by name, stamped
    with the state it answers (lockstep needs the stamp). ``ros2_control``:
    ``std_msgs/Float64MultiArray`` on ``/effort_controller/commands`` (a
    ``effort_controllers/JointGroupEffortController``), one value per joint in the order of
    ``joints``, no stamp. ``order`` maps the model's order to ``joints``' (``tau[order]``)."""

    kind: str
    topic: str
    joints: tuple[str, ...]
    order: tuple[int, ...]

    @classmethod
    def of(cls, kind: str, topic: str, joints: Sequence[str], controlled: Sequence[str]) -> CommandInterface:
        """From the parameters ``command_interface``, ``command_topic`` (empty: the kind's) and ``joints``
        (empty: the model's order); ``controlled``: the robot's controlled joints, in the model's order.
        Raises a :class:`~ftc_ros.rules.ParamError` for joints that are not those."""
        topic = topic or DEFAULT_TOPICS[kind]
        joints = tuple(j for j in joints if j) or tuple(controlled)
        if sorted(joints) != sorted(controlled):
            raise ParamError("joints", list(joints), f"the robot's controlled joints {list(controlled)}, each once, "
                             "in any order")
        return cls(kind, topic, joints, tuple(list(controlled).index(j) for j in joints))

    def array(self, tau: np.ndarray) -> list[float]:
        """The values of a ros2_control command: ``tau`` (model order) in the order of ``joints``."""
        return tau[list(self.order)].tolist()


def order_by_name(names: Sequence[str], values, expected: Sequence[str]) -> np.ndarray | None:
    """``values`` (paired with ``names``) picked and ordered as ``expected``: joints not in
    ``expected`` (a gripper's) are ignored, as joint_state_broadcaster publishes every joint of the
    hardware in its own order; None when one of ``expected`` is missing or ``values`` does not pair
    with ``names`` (:func:`missing_joints` says which)."""
    if len(values) != len(names):
        return None
    if names == expected or (len(names) == len(expected) and list(names) == list(expected)):
        return np.asarray(values, dtype=float)
    index = _index(tuple(names))
    try:
        return np.asarray([values[index[n]] for n in expected], dtype=float)
    except KeyError:
        return None


_INDEX_CACHE: dict[tuple[str, ...], dict[str, int]] = {}


def _index(names: tuple[str, ...]) -> dict[str, int]:
    """Name -> position of a message's joint list (cached: a publisher's list does not change)."""
    index = _INDEX_CACHE.get(names)
    if index is None:
        if len(_INDEX_CACHE) > 64:
            _INDEX_CACHE.clear()
        index = _INDEX_CACHE[names] = {n: i for i, n in enumerate(names)}
    return index


def missing_joints(names: Sequence[str], expected: Sequence[str]) -> list[str]:
    """The joints of ``expected`` that a message naming ``names`` lacks."""
    have = set(names)
    return [n for n in expected if n not in have]


@dataclass(frozen=True)
class Command:
    """A torque command answering the state stamped ``stamp_ns``; ``source`` names its sender.

    ``source`` is the command's ``header.frame_id``: the controller node writes its own
    identity there, so the plant can follow one controller when several publish. A ros2_control
    command (``std_msgs/Float64MultiArray``) has neither: ``stamp_ns`` None, it answers the newest
    state.
    """

    stamp_ns: int | None
    tau: np.ndarray
    source: str = ""


def command_from_array(data, joints: Sequence[str], expected: Sequence[str]) -> Command:
    """A checked ros2_control command (``Float64MultiArray.data`` in the order of ``joints``) in
    ``expected`` order; raises :class:`CommandError` (forward_command_controller drops a command of
    the wrong length; so does the plant, and says so)."""
    if len(data) != len(joints):
        raise CommandError(f"{len(data)} values; expected one for each of {list(joints)}")
    tau = order_by_name(joints, data, expected)
    if tau is None or not np.isfinite(tau).all():
        raise CommandError(f"non-finite effort {list(data)}")
    return Command(None, tau, "")


def command_from(stamp: int, names: Sequence[str], effort, expected: Sequence[str], source: str = "") -> Command:
    """A checked :class:`Command` in ``expected`` joint order; raises :class:`CommandError`."""
    tau = order_by_name(names, effort, expected)
    if tau is None:
        raise CommandError(f"names {list(names)} with {len(effort)} efforts; "
                           f"expected one effort for each of {list(expected)}")
    if not np.isfinite(tau).all():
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

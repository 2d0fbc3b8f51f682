"""Fast decoders of the run's messages in CDR: sensor_msgs/JointState and trajectory_msgs/JointTrajectory.

rclpy turns every received message into Python objects field by field (about 40 us for a
JointState here, milliseconds for a 201-point /reference window); decoding the raw bytes with
``struct`` and ``numpy.frombuffer`` takes a few microseconds. The nodes and the bag reader share
these decoders (no ROS import here). Layout (XCDR1, little or big endian; alignment relative
to the byte after the 4-byte encapsulation header). Tests check them against rclpy's serializer.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

from .timebase import stamp_to_ns


class CdrError(ValueError):
    """Bytes that are not a JointState in CDR."""


@dataclass
class JointStateView:
    """A decoded ``sensor_msgs/JointState`` (stamp in ns, the sender in frame_id, arrays per joint)."""
    stamp_ns: int
    frame_id: str
    name: list[str]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


class _Cursor:
    """Reads CDR primitives from ``data`` (after the encapsulation header) in order."""

    def __init__(self, data: bytes):
        if len(data) < 4 or data[0] != 0:
            raise CdrError("not a CDR payload")
        self.e = "<" if data[1] & 1 else ">"
        self.u32 = struct.Struct(self.e + "I")
        self.body = memoryview(data)[4:]
        self.off = 0

    def align(self, n: int) -> None:
        self.off += (-self.off) % n

    def u32_(self) -> int:
        self.align(4)
        (v,) = self.u32.unpack_from(self.body, self.off)
        self.off += 4
        return v

    def time(self) -> int:
        """builtin_interfaces Time/Duration (int32 sec, uint32 nanosec) in ns."""
        self.align(4)
        sec, nanosec = struct.unpack_from(self.e + "iI", self.body, self.off)
        self.off += 8
        return stamp_to_ns(sec, nanosec)

    def string(self) -> str:
        n = self.u32_()
        s = bytes(self.body[self.off:self.off + n - 1]).decode() if n else ""
        self.off += n
        return s

    def strings(self) -> list[str]:
        return [self.string() for _ in range(self.u32_())]

    def doubles(self) -> np.ndarray:
        n = self.u32_()
        if n:
            self.align(8)
        arr = np.frombuffer(self.body, dtype=self.e + "f8", count=n, offset=self.off)
        self.off += 8 * n
        return arr


def parse_joint_state(data: bytes) -> JointStateView:
    """Decode a serialized sensor_msgs/JointState."""
    try:
        c = _Cursor(data)
        stamp, frame_id = c.time(), c.string()
        names = c.strings()
        position, velocity, effort = c.doubles(), c.doubles(), c.doubles()
    except (struct.error, ValueError, UnicodeDecodeError) as exc:
        raise CdrError(f"malformed JointState: {exc}") from None
    return JointStateView(stamp, frame_id, names, position, velocity, effort)


@dataclass
class TrajectoryView:
    """A trajectory_msgs/JointTrajectory: point times (m,) in ns from the stamp, arrays (m, n)."""

    stamp_ns: int
    joint_names: list[str]
    time_from_start_ns: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray


def parse_joint_trajectory(data: bytes) -> TrajectoryView:
    """Decode a serialized trajectory_msgs/JointTrajectory whose points all carry positions,
    velocities and accelerations of one length (raises :class:`CdrError` otherwise)."""
    try:
        c = _Cursor(data)
        stamp = c.time()
        c.string()                                    # frame_id
        names = c.strings()
        m = c.u32_()
        times, rows = np.empty(m, dtype=np.int64), []
        for i in range(m):
            p, v, a = c.doubles(), c.doubles(), c.doubles()
            c.doubles()                               # effort
            times[i] = c.time()
            rows.append((p, v, a))
    except (struct.error, ValueError, UnicodeDecodeError) as exc:
        raise CdrError(f"malformed JointTrajectory: {exc}") from None
    n = len(names)
    if any(len(x) != n for row in rows for x in row):
        raise CdrError(f"JointTrajectory points need positions, velocities and accelerations for each of {names}")
    arrays = [np.array([row[k] for row in rows]).reshape(m, n) for k in range(3)]
    return TrajectoryView(stamp, names, times, *arrays)


def header_stamp_ns(data: bytes) -> int:
    """The stamp that opens a Clock or a Header-first message (int32 sec, uint32 nanosec after the
    4-byte CDR encapsulation header)."""
    end = "<" if data[1] & 1 else ">"
    sec, nanosec = struct.unpack_from(end + "iI", data, 4)
    return stamp_to_ns(sec, nanosec)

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


# JointState's decoder and encoder work on absolute offsets into the payload (body = offset 4 on);
# index 1 of each pair is little endian (the encapsulation's flag bit).
_U32 = (struct.Struct(">I"), struct.Struct("<I"))
_TIME = (struct.Struct(">iI"), struct.Struct("<iI"))
_F8 = (np.dtype(">f8"), np.dtype("<f8"))
_BODY = 4
_NAMES_CACHE: dict[bytes, tuple[str, tuple[str, ...]]] = {}


def _pad(off: int, n: int) -> int:
    """Offset ``off`` (into the payload) aligned to ``n`` relative to the body."""
    return off + (-(off - _BODY)) % n


def _strings_end(data: bytes, u32: struct.Struct) -> int:
    """The offset after JointState's header.frame_id and name[] (the block a sender never changes)."""
    (n,) = u32.unpack_from(data, 12)
    off = _pad(16 + n, 4)
    (count,) = u32.unpack_from(data, off)
    off += 4
    for _ in range(count):
        off = _pad(off, 4)
        (n,) = u32.unpack_from(data, off)
        off += 4 + n
    return off


def _decode_strings(data: bytes, end: int) -> tuple[str, tuple[str, ...]]:
    """frame_id and the names (payload offsets 12 to ``end``), cached by their bytes."""
    c = _Cursor(data)
    c.off = 8   # the body's offset after the stamp
    frame_id, names = c.string(), tuple(c.strings())
    if len(_NAMES_CACHE) > 64:
        _NAMES_CACHE.clear()
    _NAMES_CACHE[data[12:end]] = frame_id, names
    return frame_id, names


def parse_joint_state(data: bytes) -> JointStateView:
    """Decode a serialized sensor_msgs/JointState. A sender's frame_id and names are the same bytes in
    every message: they are decoded once and looked up by those bytes after (the 1 kHz loop's share)."""
    try:
        if len(data) < 16 or data[0] != 0:
            raise CdrError("not a CDR payload")
        little = data[1] & 1
        u32 = _U32[little]
        sec, nanosec = _TIME[little].unpack_from(data, _BODY)
        off = _strings_end(data, u32)
        frame_id, names = _NAMES_CACHE.get(data[12:off]) or _decode_strings(data, off)
        arrays = []
        for _ in range(3):
            off = _pad(off, 4)
            (n,) = u32.unpack_from(data, off)
            off = _pad(off + 4, 8) if n else off + 4
            arrays.append(np.frombuffer(data, dtype=_F8[little], count=n, offset=off))
            off += 8 * n
    except (struct.error, ValueError, UnicodeDecodeError) as exc:
        raise CdrError(f"malformed JointState: {exc}") from None
    return JointStateView(stamp_to_ns(sec, nanosec), frame_id, list(names), *arrays)


class CdrWriter:
    """XCDR1 little-endian writer of the fixed parts of a message (strings, counts); alignment relative
    to the byte after the encapsulation header."""

    def __init__(self):
        self.buf = bytearray(b"\x00\x01\x00\x00")

    def align(self, n: int) -> None:
        self.buf += b"\x00" * ((-(len(self.buf) - _BODY)) % n)

    def u32(self, v: int) -> None:
        self.align(4)
        self.buf += _U32[1].pack(v)

    def string(self, s: str) -> None:
        data = s.encode() + b"\x00"
        self.u32(len(data))
        self.buf += data


class JointStateEncoder:
    """sensor_msgs/JointState to CDR (XCDR1, little endian) for one sender's fixed frame_id and names:
    the bytes of those are built once, a message is its stamp and its arrays packed after them in
    one ``struct`` call. rclpy's deserializer reads them back as the message (the tests check it; the
    padding is zeros where rclpy's serializer leaves whatever the buffer held, and there is no
    trailing padding). rclpy's message objects check every element of every array in Python on
    assignment, which the 1 kHz loop cannot spare."""

    def __init__(self, names: list[str], frame_id: str = ""):
        self.names = list(names)
        w = CdrWriter()
        w.u32(0)   # the stamp's place (sec, nanosec): packed per message
        w.u32(0)
        w.string(frame_id)
        w.u32(len(self.names))
        for name in self.names:
            w.string(name)
        self.prefix, self.block = bytes(w.buf[:_BODY]), bytes(w.buf[12:])
        self._layouts: dict[tuple[int, int, int], struct.Struct] = {}

    def _layout(self, sizes: tuple[int, int, int]) -> struct.Struct:
        """The packing of stamp and three arrays of these lengths (alignment padding included)."""
        layout = self._layouts.get(sizes)
        if layout is None:
            fmt, off = "<iI", 12 + len(self.block)
            fmt += f"{len(self.block)}s"
            for n in sizes:
                pad = (-(off - _BODY)) % 4
                fmt, off = fmt + "x" * pad + "I", off + pad + 4
                if n:
                    pad = (-(off - _BODY)) % 8
                    fmt, off = fmt + "x" * pad + f"{n}d", off + pad + 8 * n
            layout = self._layouts[sizes] = struct.Struct(fmt)
        return layout

    def encode(self, stamp_ns: int, position=(), velocity=(), effort=()) -> bytes:
        """The CDR of the message stamped ``stamp_ns`` (ns) with these arrays (sequences of floats)."""
        position, velocity, effort = list(position), list(velocity), list(effort)
        sizes = (len(position), len(velocity), len(effort))
        sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
        values = [sec, nanosec, self.block]
        for seq in (position, velocity, effort):
            values.append(len(seq))
            values.extend(seq)
        return self.prefix + self._layout(sizes).pack(*values)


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

"""A fast decoder for sensor_msgs/JointState in CDR (the only message on the 1 kHz hot path).

rclpy turns every received message into Python objects field by field (about 40 us for a
JointState here); decoding the raw bytes with ``struct`` and ``numpy.frombuffer`` takes a few.
Layout (XCDR1, little or big endian; alignment relative to the byte after the 4-byte
encapsulation header): int32 sec, uint32 nanosec, string frame_id, sequence<string> name,
sequence<double> position, velocity, effort. A test checks it against rclpy's own serializer.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np


class CdrError(ValueError):
    """Bytes that are not a JointState in CDR."""


@dataclass
class JointStateView:
    stamp_ns: int
    frame_id: str
    name: list[str]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


def parse_joint_state(data: bytes) -> JointStateView:
    """Decode a serialized sensor_msgs/JointState."""
    if len(data) < 4 or data[0] != 0:
        raise CdrError("not a CDR payload")
    little = data[1] & 1
    e = "<" if little else ">"
    u32 = struct.Struct(e + "I")
    body = memoryview(data)[4:]
    off = 0

    def align(n: int) -> None:
        nonlocal off
        off += (-off) % n

    def read_u32() -> int:
        nonlocal off
        align(4)
        (v,) = u32.unpack_from(body, off)
        off += 4
        return v

    def read_string() -> str:
        nonlocal off
        n = read_u32()
        s = bytes(body[off:off + n - 1]).decode() if n else ""
        off += n
        return s

    def read_doubles() -> np.ndarray:
        nonlocal off
        n = read_u32()
        if n:
            align(8)
        arr = np.frombuffer(body, dtype=e + "f8", count=n, offset=off)
        off += 8 * n
        return arr

    try:
        sec, nanosec = struct.unpack_from(e + "iI", body, 0)
        off = 8
        frame_id = read_string()
        names = [read_string() for _ in range(read_u32())]
        position, velocity, effort = read_doubles(), read_doubles(), read_doubles()
    except (struct.error, ValueError, UnicodeDecodeError) as exc:
        raise CdrError(f"malformed JointState: {exc}") from None
    return JointStateView(sec * 1_000_000_000 + nanosec, frame_id, names, position, velocity, effort)

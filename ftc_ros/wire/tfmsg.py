"""tf2_msgs/msg/TFMessage and std_msgs/msg/String in CDR, with their ros2msg schemas (no ROS).

The ``tf2_msgs`` Python package is not among the wheels here, so /tf and /tf_static are written
into bags (and served to Foxglove) from these bytes: exactly what rclpy would serialize (XCDR1,
little endian; a test checks the layout against ``mcap_ros2``'s decoder). The schema text is the
rosbag2 one: the type's .msg, then each dependency after a line of 80 '='.
"""

from __future__ import annotations

import copy
import hashlib
import json
import struct
from dataclasses import dataclass

from .msgdefs import SEPARATOR, msg_text, schema_text, share_dirs
from .timebase import ns_to_stamp

TF_TYPE = "tf2_msgs/msg/TFMessage"
TF_MSG = "geometry_msgs/TransformStamped[] transforms\n"
STRING_TYPE = "std_msgs/msg/String"
_TF_DEPS = [("geometry_msgs", "TransformStamped"), ("std_msgs", "Header"), ("builtin_interfaces", "Time"),
            ("geometry_msgs", "Transform"), ("geometry_msgs", "Vector3"), ("geometry_msgs", "Quaternion")]


@dataclass(frozen=True)
class Transform:
    """One parent -> child transform: translation (3,) in m, rotation quaternion (x, y, z, w)."""

    parent: str
    child: str
    translation: tuple[float, float, float]
    rotation: tuple[float, float, float, float]


def tf_schema_text() -> str:
    """The ros2msg schema of tf2_msgs/msg/TFMessage with its dependencies' .msg texts."""
    parts = [TF_MSG.rstrip("\n")]
    for pkg, name in _TF_DEPS:
        parts += [SEPARATOR, f"MSG: {pkg}/{name}", msg_text(pkg, name).rstrip("\n")]
    return "\n".join(parts) + "\n"


def _rihs01(description: dict) -> str:
    """REP 2011 type hash of a type description (rosidl's: default values out, fixed JSON layout)."""
    h = copy.deepcopy(description)
    for td in (h["type_description"], *h["referenced_type_descriptions"]):
        for f in td["fields"]:
            f.pop("default_value", None)
    text = json.dumps(h, ensure_ascii=True, allow_nan=False, indent=None, separators=(", ", ": "), sort_keys=False)
    return "RIHS01_" + hashlib.sha256(text.encode()).hexdigest()


def tf_type_hash() -> str:
    """The RIHS01 hash of tf2_msgs/msg/TFMessage, from geometry_msgs' own type description."""
    for share in share_dirs():
        path = share / "geometry_msgs" / "msg" / "TransformStamped.json"
        if path.is_file():
            stamped = json.loads(path.read_text())["type_description_msg"]
            break
    else:
        return ""
    field = {"name": "transforms", "type": {"type_id": 145, "capacity": 0, "string_capacity": 0,   # sequence<nested>
                                            "nested_type_name": "geometry_msgs/msg/TransformStamped"},
             "default_value": ""}
    refs = sorted([stamped["type_description"], *stamped["referenced_type_descriptions"]],
                  key=lambda t: t["type_name"])
    root = {"type_name": TF_TYPE, "fields": [field]}
    return _rihs01({"type_description": root, "referenced_type_descriptions": refs})


def schema_for(type_name: str) -> str:
    """ros2msg schema text of any type the stack writes, tf2_msgs included."""
    return tf_schema_text() if type_name == TF_TYPE else schema_text(type_name)


class TfEncoder:
    """TFMessage CDR for a fixed list of (parent, child) frames: the layout (strings, alignment) is built
    once, a message is its stamp and the poses packed into it in one call (the recorder derives one per
    /joint_states). The bytes are :func:`encode_tf`'s, which is built on it."""

    def __init__(self, frames: list[tuple[str, str]]):
        self.frames = list(frames)
        fmt, off = "<I", 4   # offsets relative to the body (after the 4-byte encapsulation header)
        for parent, child in self.frames:
            fmt, off = fmt + "iI", off + 8
            for text in (parent, child):
                raw = text.encode() + b"\0"
                pad = (-off) % 4
                fmt, off = fmt + "x" * pad + f"I{len(raw)}s", off + pad + 4 + len(raw)
            pad = (-off) % 8
            fmt, off = fmt + "x" * pad + "7d", off + pad + 56
        self.layout = struct.Struct(fmt)
        self.strings = [[len(t.encode()) + 1, t.encode() + b"\0"] for pair in self.frames for t in pair]

    def encode(self, stamp_ns: int, poses: list[tuple[float, ...]]) -> bytes:
        """The message stamped ``stamp_ns`` with one pose (x, y, z, qx, qy, qz, qw) per frame pair."""
        sec, nanosec = ns_to_stamp(stamp_ns)
        values: list = [len(self.frames)]
        for i, pose in enumerate(poses):
            values += [sec, nanosec, *self.strings[2 * i], *self.strings[2 * i + 1], *pose]
        return b"\x00\x01\x00\x00" + self.layout.pack(*values)


def encode_tf(transforms: list[Transform], stamp_ns: int) -> bytes:
    """A TFMessage of ``transforms``, each stamped ``stamp_ns`` (header.frame_id = parent link)."""
    return TfEncoder([(t.parent, t.child) for t in transforms]).encode(
        stamp_ns, [(*t.translation, *t.rotation) for t in transforms])


def parse_string(data: bytes) -> str:
    """The text of a std_msgs/String in CDR."""
    end = "<" if data[1] & 1 else ">"
    (size,) = struct.unpack_from(end + "I", data, 4)
    return bytes(data[8:8 + size - 1]).decode()

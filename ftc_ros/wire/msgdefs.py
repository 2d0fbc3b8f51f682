"""``ros2msg`` schema text of a message type with its dependencies, as rosbag2 stores it.

The text is the type's ``.msg`` file followed, for every type it depends on (recursively),
by a line of 80 ``=``, a line ``MSG: pkg/Type`` and that type's ``.msg`` text. The ``.msg``
files come from ``<prefix>/share/<pkg>/msg/`` (the wheels and a ROS install both carry them).
"""

from __future__ import annotations

import os
import re
import sys
from functools import cache
from pathlib import Path

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
              "uint32", "int64", "uint64", "string", "wstring", "time", "duration"}
SEPARATOR = "=" * 80


def share_dirs() -> list[Path]:
    dirs = [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return dirs + [Path(sys.prefix) / "share"]


@cache
def msg_text(pkg: str, name: str) -> str:
    """The ``.msg`` text of ``pkg/msg/name``."""
    for share in share_dirs():
        path = share / pkg / "msg" / f"{name}.msg"
        if path.is_file():
            return path.read_text()
    raise FileNotFoundError(f"{pkg}/msg/{name}.msg not found under {[str(d) for d in share_dirs()]}")


def _field_types(text: str, pkg: str) -> list[tuple[str, str]]:
    """(pkg, Type) of the non-primitive fields of a .msg text."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        if len(parts) < 2 or "=" in parts[1]:   # constants
            continue
        base = re.sub(r"(\[.*\]|<=\d+)$", "", parts[0])
        base = re.sub(r"<=\d+$", "", base)
        if base in PRIMITIVES:
            continue
        if base == "Header":
            out.append(("std_msgs", "Header"))
        elif "/" in base:
            dep_pkg, dep = base.split("/", 1)
            out.append((dep_pkg, dep.split("/")[-1]))
        else:
            out.append((pkg, base))
    return out


def schema_text(type_name: str) -> str:
    """Full ``ros2msg`` text of ``pkg/msg/Type``."""
    pkg, _, name = type_name.split("/")
    root = msg_text(pkg, name)
    seen: list[tuple[str, str]] = []
    stack = _field_types(root, pkg)
    while stack:
        dep = stack.pop(0)
        if dep in seen:
            continue
        seen.append(dep)
        stack.extend(_field_types(msg_text(*dep), dep[0]))
    parts = [root.rstrip("\n")]
    for dep_pkg, dep in seen:
        parts += [SEPARATOR, f"MSG: {dep_pkg}/{dep}", msg_text(dep_pkg, dep).rstrip("\n")]
    return "\n".join(parts) + "\n"

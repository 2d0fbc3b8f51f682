"""The Foxglove layout for a robot: the shipped ``foxglove/ftc_ros.json``, its plots drawn for every
joint of the robot that runs.

The shipped layout is the template: in each plot, the paths of the first joint (``...[0]``, labels
ending in ``_1``) are the pattern, repeated for each of the robot's n joints in the template's order
(``[i]``, ``_<i+1>``); paths without an index stay as they are. For the 3-DOF arm the result is the
shipped file itself (a test checks it), so the file and the generator cannot drift apart.
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

from ..arm.resources import share_dir

INDEXED = re.compile(r"^(?P<field>.+)\[(?P<i>\d+)\]$")


def template_path() -> Path:
    """The shipped layout (source tree or ``share/ftc_ros/foxglove/``)."""
    return share_dir() / "foxglove" / "ftc_ros.json"


def _per_joint(paths: list[dict], n: int) -> list[dict]:
    pattern = [p for p in paths if (m := INDEXED.match(p["value"])) and m["i"] == "0"]
    if not pattern:
        return paths
    fixed = [p for p in paths if not INDEXED.match(p["value"])]
    out = []
    for i in range(n):
        for p in pattern:
            label = re.sub(r"_1$", f"_{i + 1}", p.get("label", ""))
            out.append({**p, "value": f"{INDEXED.match(p['value'])['field']}[{i}]", "label": label})
    return out + fixed


def layout_for(n_joints: int, template: dict | None = None) -> dict:
    """The layout with one plot line per joint per quantity, for a robot of ``n_joints`` joints."""
    if n_joints < 1:
        raise ValueError(f"a layout needs at least one joint, not {n_joints}")
    layout = copy.deepcopy(template if template is not None else json.loads(template_path().read_text()))
    for config in layout["configById"].values():
        if isinstance(config.get("paths"), list):
            config["paths"] = _per_joint(config["paths"], n_joints)
    return layout


def write_layout(n_joints: int, out: Path) -> Path:
    """:func:`layout_for` written to ``out`` (JSON, as Foxglove's "Import layout" reads it)."""
    out.write_text(json.dumps(layout_for(n_joints), indent=2) + "\n")
    return out

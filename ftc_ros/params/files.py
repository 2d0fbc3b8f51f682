"""ROS 2 parameter files read as ROS reads them, without ROS: strict YAML, sections, flat names.

``/**`` applies to every node and a node's own section (``/plant`` or ``plant``) wins over it;
the values are flattened to the names the nodes declare (``fault.rho.amplitude``).
"""

from __future__ import annotations

import copy
from functools import lru_cache
from pathlib import Path
from typing import Any

from ..arm.resources import default_params_file
from ..wire import yamlio


def flatten(tree: dict, prefix: str = "") -> dict[str, Any]:
    """Nested mapping -> ``{"a.b.c": leaf}``."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


#: The nodes of a run whose sections of a parameter file ``ftc-ros simulate`` applies (in this
#: order over ``/**``: a name in two sections takes the later one's value, the plant's last).
RUN_NODES = ("link", "trajectory", "controller", "plant")


def params_file_sections(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """A ROS 2 parameter file's sections, flat: ``{"/**": {...}, "/plant": {...}}`` (a node's section
    named with or without its slash). Strict YAML (:mod:`ftc_ros.wire.yamlio`): no aliases, at most
    10 MB, every error one line."""
    path = Path(path) if path else default_params_file()
    doc = yamlio.read_file(path, "parameter file") or {}
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: not a ROS 2 parameter file (top level must be a mapping of node names)")
    sections: dict[str, dict[str, Any]] = {}
    for section, body in doc.items():
        if not isinstance(body, dict) or "ros__parameters" not in body:
            raise ValueError(f"{path}: section {section!r} has no 'ros__parameters'")
        params = body["ros__parameters"] or {}
        if not isinstance(params, dict):
            raise ValueError(f"{path}: section {section!r}: ros__parameters must be a mapping of names")
        name = str(section) if str(section).startswith("/") else "/" + str(section)
        sections.setdefault(name, {}).update(flatten(params))
    return sections


def load_params_file(path: str | Path | None = None, node: str | None = None) -> dict[str, Any]:
    """Flat parameters of a ROS 2 parameter file as ROS applies them: ``/**`` first, then the node's
    own section (it wins). For ``node`` None (a run in one process): ``/**``, then the sections of
    :data:`RUN_NODES`."""
    sections = params_file_sections(path)
    flat = dict(sections.get("/**", {}))
    for name in ([node] if node else RUN_NODES):
        flat.update(sections.get("/" + name.strip("/"), {}))
    return flat


@lru_cache(maxsize=1)
def _packaged() -> dict[str, Any]:
    return load_params_file()


def packaged_params() -> dict[str, Any]:
    """The packaged config/paper.yaml, flat (the defaults marked FROM_FILE): read once per process, a copy."""
    return copy.deepcopy(_packaged())


def packaged_value(name: str) -> Any:
    """One value of the packaged config/paper.yaml (a copy)."""
    return copy.deepcopy(_packaged()[name])

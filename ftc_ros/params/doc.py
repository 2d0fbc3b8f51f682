"""The parameter tables of docs/parameters.md, generated from the declarations (``./scripts/gen-params``;
test/test_param_docs.py fails when the page is stale): one table per node, every parameter with its
type, default, unit, meaning, what is allowed and whether it is read-only, then the rules over several."""

from __future__ import annotations

import json
from typing import Any

from ..laws import LAWS
from ..rules import FROM_FILE
from .record import RECORDS, _static_table, default_of
from .schema import CROSS, _type_name, node_params

INTRO = """# Parameters

Every node's parameters, generated from their one declaration (`ftc_ros/params/schema.py`, the
encoders' in `ftc_ros/arm/sensors.py`, fault detection's in `ftc_ros/laws/detection.py`, each law's
gains in its dataclass) by `./scripts/gen-params`; a test fails when this page is stale. The same
declarations give the nodes' ROS declarations, `<node> --help`, `ftc-ros param describe NODE NAME`,
the checks at start-up and on `ros2 param set`, the names and types `--set`, `--event` and study
files may use, and the typed records the core reads (`ftc_ros/params/records.py`).

A default `config/paper.yaml` is that file's value: the paper's scenario. Whatever is not read-only
may change while the node runs (`ros2 param set`, `--event`), under the same rules. A law's gain
given as one value is used for every joint; on an arm of other than 3 joints, a gain no file gives
is its law's own default.
"""


def _cell(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, str) else (value or '""')
    return f"`{text}`".replace("|", "\\|")


def _words(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def node_table(node: str) -> list[str]:
    """The markdown table of one node's fixed declarations and the rules over several of them."""
    table = _static_table(node)
    lines = [f"## /{node}", "", "| name | type | default | unit | meaning | allowed | read-only |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, p in table.items():
        value = ("config/paper.yaml: " if p.default == FROM_FILE else "") + _cell(default_of(name, p))
        kind = _words(p.rule.types or _type_name(default_of(name, p)))
        lines.append(f"| `{name}` | {kind} | {value} | {p.rule.unit} | "
                     f"{_words(p.rule.doc)} | {_words(p.rule.allowed)} | {'yes' if p.read_only else ''} |")
    cross = CROSS.get(node, ())
    if cross:
        lines += ["", "Rules over several parameters:", ""]
        lines += [f"- {', '.join(f'`{n}`' for n in c.names[:6])}{', ...' if len(c.names) > 6 else ''}: "
                  f"{_words(c.requires)}" for c in cross]
    return lines


def gains_table() -> list[str]:
    """Every built-in law's gains (/controller), with their defaults as the packaged file gives them."""
    table = node_params("controller").table()
    lines = ["## /controller: the laws' gains", "", "| name | default | meaning | allowed |",
             "| --- | --- | --- | --- |"]
    builtin = {name for name, cls in LAWS.items() if cls.__module__.startswith("ftc_ros.")}   # not a plugin's
    for name, p in table.items():
        if name.partition(".")[0] in builtin and "." in name:
            lines.append(f"| `{name}` | {_cell(default_of(name, p))} | {_words(p.rule.doc)} | "
                         f"{_words(p.rule.allowed)} |")
    return lines


def parameters_markdown() -> str:
    """The text of docs/parameters.md."""
    lines = [INTRO]
    for node in RECORDS:
        lines += [*node_table(node), ""]
        if node == "controller":
            lines += [*gains_table(), ""]
    return "\n".join(lines).rstrip() + "\n"

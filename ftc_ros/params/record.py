"""A node's parameters as one typed, frozen record: declared defaults, then the files, then the overrides,
every check at construction (as generate_parameter_library's generated struct).

The records themselves (:mod:`ftc_ros.params.records`: ``PlantParams``, ``ControllerParams``, ...) are
generated from the declarations of :mod:`ftc_ros.params.schema` by :func:`records_source`
(``./scripts/gen-params``; a test fails when the file is stale), one field per declared parameter
(``fault.rho.offset`` is ``fault_rho_offset``), lists as tuples. The core reads fields; a change while
running is :meth:`NodeRecord.changed`: a new record through the same checks.
"""

from __future__ import annotations

import copy
import dataclasses
import textwrap
from collections.abc import Iterable, Mapping
from typing import Any, ClassVar, TypeVar

from ..rules import FROM_FILE, Param, check, unknown_param
from . import schema
from .files import packaged_value

R = TypeVar("R", bound="NodeRecord")


def field_name(name: str) -> str:
    """The record's field of a declared parameter: ``fault.rho.offset`` -> ``fault_rho_offset``."""
    return name.replace(".", "_")


def default_of(name: str, p: Param) -> Any:
    """A declared parameter's default, :data:`~ftc_ros.rules.FROM_FILE` read from the packaged
    config/paper.yaml (once per process); a list is a fresh copy."""
    return packaged_value(name) if p.default == FROM_FILE else copy.deepcopy(p.default)


def value_in(flat: Mapping[str, Any], name: str) -> Any:
    """``flat``'s value of a declared parameter of the run's nodes, or its declared default: what a run
    of ``flat`` will hold (for the names study files derive from, before the records are built)."""
    if name in flat:
        return flat[name]
    for node in ("plant", "trajectory", "link"):
        table = schema.node_params(node).table()
        if name in table:
            return default_of(name, table[name])
    raise unknown_param(name, f"{name!r} is not a parameter of /plant, /trajectory or /link")


def check_node(node: str, flat: dict[str, Any], joint_names: Iterable[str], names: Iterable[str] | None = None,
               now: float = 0.0, given: Iterable[str] | None = None) -> None:
    """Every check of ``node``'s parameters (``flat``: all of them; ``names``: the one-value rules of only
    these; the rules over several always run): the start-up check and a change's are this one. /controller:
    the active law's gains and those of the laws ``given`` (or ``names``) name, not an inactive law's
    defaults (which may be for another arm)."""
    joints = list(joint_names)
    if node == "plant":
        schema.check_plant(flat, joints, names, now=now)
    elif node == "controller":
        named = list(given if given is not None else (names if names is not None else flat))
        schema.check_controller(flat, len(joints), names, joints, laws={n.partition(".")[0] for n in named})
    elif node == "trajectory":
        schema.check_trajectory(flat, len(joints))
    else:
        check(schema.node_params(node).rules, flat, names)


def _static_table(node: str) -> dict[str, Param]:
    """The node's declarations fixed in the schema (not the laws' gains: each installed law adds its own)."""
    if node == "controller":
        return {"control_law": schema.controller_table()["control_law"], **schema.CONTROLLER}
    return schema.node_params(node).table()


def _frozen(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


def _thawed(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


@dataclasses.dataclass(frozen=True)
class NodeRecord:
    """One node's parameters, complete and checked (a generated subclass per node)."""

    NODE: ClassVar[str] = ""

    @classmethod
    def names(cls) -> dict[str, str]:
        """``{declared name: field}`` of the node's fixed declarations (the laws' gains aside)."""
        cached = cls.__dict__.get("_names")
        if cached is None:
            cached = {name: field_name(name) for name in _static_table(cls.NODE)}
            type.__setattr__(cls, "_names", cached)
        return cached

    @classmethod
    def doubles(cls) -> frozenset[str]:
        """The fields that hold doubles (an integer given for one is taken as its float, as ROS takes it)."""
        cached = cls.__dict__.get("_doubles")
        if cached is None:
            cached = frozenset(f.name for f in dataclasses.fields(cls) if f.type == "float")
            type.__setattr__(cls, "_doubles", cached)
        return cached

    @classmethod
    def declared(cls) -> dict[str, Param]:
        """The node's declarations (the schema's table: for /controller, every registered law's gains too)."""
        return schema.node_params(cls.NODE).table()

    @classmethod
    def build(cls: type[R], values: Mapping[str, Any], joint_names: Iterable[str] = (), now: float = 0.0) -> R:
        """The record of ``values`` (a run's flat parameters: the names of other nodes are theirs) over the
        declared defaults; every check of the node (:func:`check_node`) before it exists."""
        table, joints = cls.declared(), list(joint_names)
        flat = {name: values[name] if name in values else cls._default(name, p, len(joints))
                for name, p in table.items()}
        check_node(cls.NODE, flat, joints, now=now, given=[n for n in table if n in values])
        return cls._of(flat)

    @classmethod
    def _default(cls, name: str, p: Param, n: int) -> Any:
        """The declared default; a law's gain whose packaged value (the paper's, for its 3 joints) does not
        fit an arm of ``n`` joints is the law's own default (one value broadcast), as the law takes it."""
        value = default_of(name, p)
        if name not in cls.names() and isinstance(value, list) and len(value) not in (1, n):
            return schema.law_defaults(name.partition(".")[0])[name]
        return value

    @classmethod
    def _of(cls: type[R], flat: dict[str, Any]) -> R:
        names, doubles, fields, extra = cls.names(), cls.doubles(), {}, {}
        for name, value in flat.items():
            key = names.get(name)
            if key is None:   # /controller: the registered laws' gains
                extra[name] = _frozen(value)
                continue
            if key in doubles and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            fields[key] = _frozen(value)
        record = cls(**fields)
        object.__setattr__(record, "_extra", extra)
        return record

    def changed(self: R, changes: Mapping[str, Any], joint_names: Iterable[str] = (), now: float = 0.0) -> R:
        """A new record with ``changes`` (declared names) through the same checks: the one-value rules of
        what changed, and every rule over several parameters."""
        flat = self.flat()
        for name in changes:
            if name not in flat:
                raise unknown_param(name, schema.unknown_message(name, flat, f"/{self.NODE}"))
        flat.update(changes)
        check_node(self.NODE, flat, joint_names, names=list(changes), now=now)
        return type(self)._of(flat)

    def flat(self) -> dict[str, Any]:
        """``{declared name: value}`` (lists as lists), in declaration order."""
        out = {name: _thawed(getattr(self, f)) for name, f in self.names().items()}
        out.update({k: _thawed(v) for k, v in getattr(self, "_extra", {}).items()})
        return out

    def __getitem__(self, name: str) -> Any:
        """The value of a declared name (``record["fault.rho.offset"]``)."""
        field = self.names().get(name)
        if field is not None:
            return getattr(self, field)
        extra = getattr(self, "_extra", {})
        if name in extra:
            return extra[name]
        raise KeyError(f"{name!r} is not a parameter of /{self.NODE}")


# ----- the generated module ----------------------------------------------------------------------------
RECORDS = {"plant": "PlantParams", "controller": "ControllerParams", "trajectory": "TrajectoryParams",
           "link": "LinkParams", "recorder": "RecorderParams", "foxglove": "FoxgloveParams"}


def _annotation(value: Any, p: Param) -> str:
    if p.rule.types:
        return p.rule.types
    if isinstance(value, bool):
        return "bool"
    for kind, word in ((int, "int"), (float, "float"), (str, "str")):
        if isinstance(value, kind):
            return word
    if isinstance(value, (list, tuple)):
        inner = sorted({_annotation(v, p) for v in value}) or ["float"]
        return f"tuple[{' | '.join(inner)}, ...]"
    return "Any"


def _docstring(text: str) -> list[str]:
    wrapped = textwrap.wrap(text.replace('"""', "'''").replace("\\", "/"), 108)
    if len(wrapped) == 1:
        return [f'    """{wrapped[0]}"""']
    return [f'    """{wrapped[0]}', *(f"    {w}" for w in wrapped[1:]), '    """']


def records_source() -> str:
    """The text of :mod:`ftc_ros.params.records`, from the declarations."""
    lines = ['"""The nodes\' parameter records, GENERATED from ftc_ros/params/schema.py by ./scripts/gen-params:',
             'do not edit (test/test_param_docs.py fails when it is stale)."""', "",
             "from __future__ import annotations", "", "from dataclasses import dataclass", "",
             "from .record import NodeRecord", ""]
    for node, cls in RECORDS.items():
        table = _static_table(node)
        fields = [field_name(name) for name in table]
        assert len(set(fields)) == len(fields), f"{node}: two parameters share a field name"
        lines += ["", "@dataclass(frozen=True)", f"class {cls}(NodeRecord):",
                  f'    """/{node}\'s parameters (``ftc-ros param describe {node} NAME``)."""', "",
                  f'    NODE = "{node}"', ""]
        for name, p in table.items():
            unit = f" [{p.rule.unit}]" if p.rule.unit else ""
            lines.append(f"    {field_name(name)}: {_annotation(default_of(name, p), p)}")
            lines += _docstring(f"``{name}``: {p.rule.doc}{unit}")
    return "\n".join(lines) + "\n"

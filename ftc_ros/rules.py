"""The vocabulary of parameters, at the ground of the package: a rule, a declared parameter, the refusals.

A :class:`Rule` says what is allowed in words (the text of the refusal) and checks a value; a
:class:`Param` is one declared parameter (default, rule, read-only). Every refusal of a value, by
any node, ``simulate`` or a study, is a :class:`ParamError`: ``parameter NAME = VALUE is not
allowed: NAME must be ALLOWED``; a scheduled change that cannot happen is an :class:`EventError`. The
declarations themselves are in :mod:`ftc_ros.params.schema` (one table per node), and next to the
models they configure where those own them (the encoder model's ``sensor.*`` in
:mod:`ftc_ros.arm.sensors`, fault detection's in :mod:`ftc_ros.laws.detection`, each law's gains in
its dataclass). This module imports nothing of the package: every layer may use it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any


class ParamError(ValueError):
    """A parameter value that is not allowed: names the parameter, the value and what is allowed."""

    def __init__(self, name: str, value: Any, allowed: str, message: str | None = None):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(message or f"parameter {name} = {value!r} is not allowed: {name} must be {allowed}")


def unknown_param(name: str, message: str) -> ParamError:
    """The refusal of a name no node (or not this node) declares; ``message`` names the closest ones."""
    return ParamError(name, None, "a declared parameter", message)


class EventError(ValueError):
    """A scheduled change (``--event``, ``events:``) that is malformed or names what cannot change."""


@dataclass(frozen=True)
class Rule:
    """What a parameter may hold: ``allowed`` (words), ``check`` (value -> bool), ``doc`` and unit."""

    allowed: str
    check: Callable[[Any], bool]
    doc: str = ""
    unit: str = ""
    types: str = ""   # the record's type where the default's does not say it all (a joint: str | int)


@dataclass(frozen=True)
class Param:
    """One declared parameter: its default (:data:`FROM_FILE`: the packaged config/paper.yaml's
    value), its rule (meaning, unit, what is allowed) and whether it is read-only (fixed once the
    node runs; everything else may change while running, checked by the same rule)."""

    default: Any
    rule: Rule
    read_only: bool = False


@dataclass(frozen=True)
class Cross:
    """A rule over several parameters of one node, or over one and the robot: the ``names`` it reads,
    what it ``requires`` (in words: ``param describe`` and the parameter tables list it under each
    name) and its ``test(values, joint_names)``, which raises a :class:`ParamError` naming the value."""

    names: tuple[str, ...]
    requires: str
    test: Callable[[Mapping[str, Any], Sequence[str]], Any]


#: The default of a parameter whose value the packaged config/paper.yaml holds (the paper's scenario).
FROM_FILE = "<config/paper.yaml>"


def _number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def at_least(lo: float, doc: str = "", unit: str = "", strict: bool = False, hi: float = 1e9) -> Rule:
    """A finite number >= lo (> lo with ``strict``) and <= hi (default 1e9: no overflow downstream)."""
    word = ">" if strict else ">="
    return Rule(f"a finite number {word} {lo:g} and <= {hi:g}",
                lambda x: _number(x) and (x > lo if strict else x >= lo) and x <= hi, doc, unit)


def number(doc: str = "", unit: str = "") -> Rule:
    """Any finite number."""
    return Rule("a finite number", _number, doc, unit)


def positive(doc: str = "", unit: str = "") -> Rule:
    """A finite number > 0 (no upper bound)."""
    return Rule("a number > 0", lambda x: _number(x) and x > 0, doc, unit)


def nonnegative(doc: str = "", unit: str = "") -> Rule:
    """A finite number >= 0 (no upper bound)."""
    return Rule("a finite number >= 0", lambda x: _number(x) and x >= 0, doc, unit)


def number_in(lo: float, hi: float, doc: str = "", unit: str = "", words: str = "a finite number") -> Rule:
    """A finite number in [lo, hi]."""
    return Rule(f"{words} in [{lo:g}, {hi:g}]", lambda x: _number(x) and lo <= x <= hi, doc, unit)


def probability(doc: str = "") -> Rule:
    """A finite number in [0, 1]."""
    return number_in(0.0, 1.0, doc, words="a probability")


def integer_in(lo: int, hi: int, doc: str = "") -> Rule:
    """An integer in lo..hi (a bool is not one)."""
    return Rule(f"an integer in {lo}..{hi}", lambda x: isinstance(x, int) and not isinstance(x, bool)
                and lo <= x <= hi, doc)


def integer_at_least(lo: int, doc: str = "") -> Rule:
    """An integer >= lo (a bool is not one)."""
    return Rule(f"an integer >= {lo}", lambda x: isinstance(x, int) and not isinstance(x, bool) and x >= lo, doc)


def choice(options: Iterable[str], doc: str = "") -> Rule:
    """One of ``options``."""
    options = tuple(options)
    return Rule(f"one of {', '.join(options)}", lambda x: x in options, doc)


def boolean(doc: str = "") -> Rule:
    """true or false (a YAML boolean, not a string)."""
    return Rule("true or false", lambda x: isinstance(x, bool), doc)


def text(doc: str = "") -> Rule:
    """Any string."""
    return Rule("a string", lambda x: isinstance(x, str), doc)


def finite_vector(doc: str = "", unit: str = "") -> Rule:
    """A non-empty list of finite numbers (its length is checked against the joints where they are known)."""
    return Rule("a list of finite numbers, one per joint",
                lambda x: isinstance(x, (list, tuple)) and len(x) > 0 and all(_number(v) for v in x), doc, unit)


def rules_of(table: dict[str, Param]) -> dict[str, Rule]:
    """The rules of a table of declared parameters."""
    return {name: p.rule for name, p in table.items()}


def check(rules: dict[str, Rule], flat: dict[str, Any], names: Iterable[str] | None = None) -> None:
    """Raise :class:`ParamError` for the first value in ``names`` (default: all) that breaks its rule."""
    for name in rules if names is None else names:
        rule = rules.get(name)
        if rule is not None and name in flat and not rule.check(flat[name]):
            raise ParamError(name, flat[name], rule.allowed)


def seconds_in(lo: float, hi: float, doc: str) -> Rule:
    """A wall-clock period in (lo, hi] seconds."""
    return Rule(f"a number of seconds in ({lo:g}, {hi:g}]", lambda x: _number(x) and lo < x <= hi, doc, "s")


def cpu_list(doc: str = "") -> Rule:
    """[-1] (no pinning), or CPU numbers 0..1023, each once."""
    return Rule("[-1] (the operating system's choice) or a list of distinct CPU numbers in 0..1023",
                lambda x: isinstance(x, (list, tuple)) and len(x) > 0 and all(
                    isinstance(v, int) and not isinstance(v, bool) for v in x) and (
                    list(x) == [-1] or (len(set(x)) == len(x) and all(0 <= v <= 1023 for v in x))), doc)


def strings(doc: str = "") -> Rule:
    """A list of strings."""
    return Rule("a list of strings", lambda x: isinstance(x, (list, tuple)) and all(isinstance(v, str) for v in x),
                doc)


def describe(rules: dict[str, Rule], name: str) -> str:
    """One help line: meaning, unit and what is allowed."""
    rule = rules.get(name)
    if rule is None:
        return ""
    unit = f" [{rule.unit}]" if rule.unit else ""
    return f"{rule.doc}{unit}; {rule.allowed}"

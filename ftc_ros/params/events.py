"""Parameter changes scheduled at sim times: ``--event T:NODE:NAME=VALUE`` (no ROS).

An event sets NODE's parameter NAME to VALUE at the first control period whose time is >= T
(compared in integer nanoseconds, so ``12.0`` is exactly period 12000 at 1 ms). Events of
different nodes at one T act in the same period. ``ftc-ros simulate`` applies them in its loop;
over ROS, every node gets the whole schedule as its read-only parameter ``events`` (a string
array of ``T:NODE:NAME=VALUE``) and applies its own through its parameter services, as
``ros2 param set`` would (so they are checked by the node's rules and recorded on
``/parameter_events``):

- ``/controller``: on the state of that period, before its command is computed;
- ``/plant``: once the plant has reached that period's time, before it publishes the state
  (the encoders measure it, and the period's integration uses it);
- ``/trajectory``: its parameters are all read-only, so no event may name it.

Values are YAML scalars or lists (never evaluated), as ``--set`` takes them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import yaml

from ..rules import EventError
from ..wire import yamlio
from ..wire.timebase import seconds_to_ns

EVENT_NODES = ("/plant", "/controller", "/trajectory")


@dataclass(frozen=True)
class ParamEvent:
    """NODE's parameter NAME becomes VALUE at the first control period whose time is >= ``t``."""

    t: float
    node: str
    name: str
    value: Any

    @property
    def t_ns(self) -> int:
        """The event's time in integer nanoseconds (the stamps' unit): the first state with a stamp >= it applies it."""
        return seconds_to_ns(self.t)

    def text(self) -> str:
        """``T:NODE:NAME=VALUE`` (what :func:`parse_event` reads back)."""
        value = yaml.safe_dump(self.value, default_flow_style=True).strip().removesuffix("...").strip()
        return f"{self.t!r}:{self.node}:{self.name}={value}"

    def as_dict(self) -> dict:
        return {"t": self.t, "node": self.node, "name": self.name, "value": self.value}


def parse_event(text: str) -> ParamEvent:
    """``"12.0:/controller:control_law=aftc_stsmc"`` -> a :class:`ParamEvent` (syntax only)."""
    head, sep, raw = str(text).partition("=")
    parts = head.split(":")
    if not sep or len(parts) != 3:
        raise EventError(f"--event expects T:NODE:NAME=VALUE (e.g. 12.0:/controller:control_law=aftc_stsmc), "
                         f"got {text!r}")
    t_text, node, name = (p.strip() for p in parts)
    try:
        t = float(t_text)
    except ValueError:
        raise EventError(f"--event {text!r}: the time {t_text!r} is not a number of seconds") from None
    if not (math.isfinite(t) and 0 <= t <= 1e9):
        raise EventError(f"--event {text!r}: the time must be a finite number of seconds in [0, 1e9]")
    node = "/" + node.lstrip("/")
    if node not in EVENT_NODES:
        raise EventError(f"--event {text!r}: unknown node {node!r}; events go to {', '.join(EVENT_NODES)}")
    try:
        value = yamlio.loads(raw, f"--event {text!r}")
    except yamlio.YamlError as exc:
        raise EventError(str(exc)) from None
    return ParamEvent(t, node, name, value)


def parse_events(items) -> list[ParamEvent]:
    """Every ``--event``, in time order (events at one time keep the order given)."""
    return sorted((parse_event(i) for i in items or ()), key=lambda e: e.t)


class Schedule:
    """The events of one node (or all), handed out as sim time reaches them. ``next_ns`` is the time of
    the next one (infinity when none is left): a loop compares it with the period's time, one
    comparison per step, and calls :meth:`due` only when it has come."""

    def __init__(self, events: list[ParamEvent], node: str | None = None):
        self.pending = [e for e in sorted(events, key=lambda e: e.t) if node is None or e.node == node]
        self._next()

    def _next(self) -> None:
        self.next_ns = self.pending[0].t_ns if self.pending else math.inf

    def due(self, time_ns: int) -> list[ParamEvent]:
        """The events whose time has come at a period starting at ``time_ns`` (removed from the schedule)."""
        out = []
        while self.pending and self.pending[0].t_ns <= time_ns:
            out.append(self.pending.pop(0))
        self._next()
        return out

    def __len__(self) -> int:
        return len(self.pending)

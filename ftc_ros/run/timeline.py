"""Where a lockstep step goes: named marks on the system's monotonic clock, per process.

With ``FTC_ROS_TIMELINE=<prefix>`` in a node's environment, the plant and the controller note the
moments of each step (a command in, decoded, the plant stepped, the state published; a state in,
decoded, its command computed and published) and write them to ``<prefix>_<role>.npz`` when they
close. CLOCK_MONOTONIC is one clock for every process of the machine, so :func:`step_breakdown`
can put the two processes' marks on one time line: how long each side works and how long DDS
takes to carry a message between them (``ftc-ros bench ros``'s table "where a lockstep step
goes"). Without the variable a mark is one call to a function that does nothing.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

ENV = "FTC_ROS_TIMELINE"
#: The plant's marks of one step, in order: a command in, decoded, checked (offered to the run), the
#: plant stepped, the state's publish called and returned, the callback's end.
PLANT_MARKS = ("p_in", "p_decoded", "p_checked", "p_stepped", "p_pub0", "p_pub1", "p_out")
#: The controller's: a state in, decoded, ordered and checked, the command computed, its publish
#: called and returned, the callback's end.
CONTROLLER_MARKS = ("c_in", "c_decoded", "c_checked", "c_law", "c_pub0", "c_pub1", "c_out")


class Timeline:
    """One process's marks (nothing kept unless ``FTC_ROS_TIMELINE`` is set)."""

    def __init__(self, role: str, prefix: str | None = None):
        prefix = os.environ.get(ENV) if prefix is None else prefix
        self.path = Path(f"{prefix}_{role}.npz") if prefix else None
        self.marks: dict[str, list[int]] = {}
        if self.path is None:
            self.mark = _nothing

    def mark(self, name: str) -> None:
        """Note the moment ``name`` now (ns of CLOCK_MONOTONIC)."""
        self.marks.setdefault(name, []).append(time.monotonic_ns())

    def save(self) -> Path | None:
        """Write the marks (one array per name) to the file; None when off."""
        if self.path is None:
            return None
        np.savez(self.path, **{k: np.asarray(v, dtype=np.int64) for k, v in self.marks.items()})
        return self.path


def _nothing(name: str) -> None:
    return None


def load(path: str | Path) -> dict[str, np.ndarray]:
    """The marks a :class:`Timeline` saved."""
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def _stats(values_ns: np.ndarray) -> tuple[float, float, float]:
    us = np.asarray(values_ns, dtype=float) / 1e3
    return float(np.median(us)), float(np.mean(us)), float(np.percentile(us, 90))


def _chain(marks: dict[str, np.ndarray], names: tuple[str, ...], skip: int) -> list[tuple[str, np.ndarray]]:
    """Intervals between consecutive marks of one callback (``skip`` first steps left out); each mark
    is paired with the first of the next name at or after it, so that a mark some callbacks lack
    (the first state has no command before it) does not shift the pairs."""
    present = [n for n in names if n in marks and len(marks[n])]
    return [(f"{a} -> {b}", _after(marks[a], marks[b], skip)) for a, b in zip(present, present[1:])]


def _after(first: np.ndarray, then: np.ndarray, skip: int) -> np.ndarray:
    """For each moment of ``first``, the time until the first moment of ``then`` at or after it."""
    idx = np.searchsorted(then, first)
    ok = idx < len(then)
    return (then[idx[ok]] - first[ok])[skip:]


def step_breakdown(plant: dict[str, np.ndarray], controller: dict[str, np.ndarray],
                   skip: int = 500) -> list[tuple[str, float, float, float]]:
    """Rows (what, median, mean, p90 in us) of a lockstep run's step: the period, each process's
    stretches and the two DDS hops (state: the plant's publish call to the controller's callback;
    command: the controller's publish call to the plant's)."""
    rows = [("step period (a command in to the next)", *_stats(np.diff(plant["p_in"])[skip:]))]
    rows += [(f"plant: {label}", *_stats(v)) for label, v in _chain(plant, PLANT_MARKS, skip)]
    state_hop, command_hop = _hops(plant, controller, skip)
    rows.append(("DDS: state, the plant's publish called -> the controller's callback", *_stats(state_hop)))
    rows += [(f"controller: {label}", *_stats(v)) for label, v in _chain(controller, CONTROLLER_MARKS, skip)]
    rows.append(("DDS: command, the controller's publish called -> the plant's callback", *_stats(command_hop)))
    return rows


def _hops(plant: dict[str, np.ndarray], controller: dict[str, np.ndarray], skip: int) -> tuple[np.ndarray, np.ndarray]:
    """The two DDS hops of each step: the plant's publish call to the controller's callback (the state),
    the controller's publish call to the plant's (the command)."""
    return _after(plant["p_pub0"], controller["c_in"], skip), _after(controller["c_pub0"], plant["p_in"], skip)


def critical_path(plant: dict[str, np.ndarray], controller: dict[str, np.ndarray], skip: int = 500) -> dict[str, float]:
    """The medians (us) of what a lockstep step waits for, in order: the plant's work from a command in
    to its state's publish call (``plant``), the state's hop, the controller's work from the state in
    to its command's publish call (``controller``), the command's hop; and ``work`` and ``hops``, their
    sums. A step's period is at least their sum (what either side does after its publish call is off
    the path when it ends before the other side answers)."""
    state_hop, command_hop = _hops(plant, controller, skip)
    out = {"plant": _stats(_after(plant["p_in"], plant["p_pub0"], skip))[0], "state_hop": _stats(state_hop)[0],
           "controller": _stats(_after(controller["c_in"], controller["c_pub0"], skip))[0],
           "command_hop": _stats(command_hop)[0]}
    out["work"], out["hops"] = out["plant"] + out["controller"], out["state_hop"] + out["command_hop"]
    return out


def ratio_budget(path: dict[str, float], round_trip_per_s: float, ratio: float = 0.6) -> str:
    """One sentence: the step against the bare round trip at ``ratio`` (issue 20's 0.6x): how long a
    step may take, and what that leaves the two nodes' work beside the hops measured."""
    allowed = 1e6 / (ratio * round_trip_per_s)
    left = allowed - path["hops"]
    return (f"On the path of a step (medians): the plant's work {path['plant']:,.0f} us, the state's hop "
            f"{path['state_hop']:,.0f}, the controller's work {path['controller']:,.0f}, the command's hop "
            f"{path['command_hop']:,.0f}: {path['work'] + path['hops']:,.0f} us. At {ratio:g}x the bare round trip "
            f"({1e6 / round_trip_per_s:,.0f} us, {round_trip_per_s:,.0f}/s) a step may take {allowed:,.0f} us; beside "
            f"these hops that leaves {left:,.0f} us for the two nodes' work, against {path['work']:,.0f}.")

"""Is every message of the run in the bag? Expected against recorded, per topic (no ROS).

The recorder tallies the header stamps it writes (:class:`Tally`); at the end it knows from the
plant's last ``plant: run`` status how many periods were stepped (``steps``, N) and in which
``mode``, and from the nodes' parameters the control period, the reference window and the signal
decimation. What the run published follows from them:

- ``/joint_states`` (and ``/plant/true_joint_states`` when recorded): one state per stamp
  k Ts, k = 0..N (re-sends of a stamp count once);
- ``/joint_commands``: one answer per step, stamps k Ts, k = 0..N-1;
- ``/reference``: the trajectory node's windows tile the timeline, one every ``window`` periods
  (stamps i window Ts), each of those that starts before state N;
- ``/controller/tracking_error`` (every law's signal, with ``publish_signals``): the states
  k = d-1, 2d-1, ... < N, d = ``signal_decimation``;
- every other topic: recorded only (``expected`` null).

In lockstep the bag must hold all of it (the recorder is part of the loop's gate); ``report``
refuses a lockstep bag with a hole. In realtime the loss is measured and shown.

The recorder stores its count in the bag; ``report`` never trusts it: it counts again from the
messages (:func:`run_completeness` over the bag's own ``/fault_status`` and parameters) and
refuses a bag whose record and messages disagree (:func:`disagreement`).
"""

from __future__ import annotations

from collections import Counter, defaultdict

import numpy as np

from ..arm.trajectory import window_periods
from ..wire.cdr import header_stamp_ns
from ..wire.timebase import ns_to_seconds

STAMPED = ("/joint_states", "/plant/true_joint_states", "/joint_commands", "/reference",
           "/controller/tracking_error")


class StampSet:
    """The header stamps of one topic, in memory that grows with the holes, not the messages: runs
    ``[first, last, step]`` of evenly spaced stamps (a lockstep run of any length is one run). A
    re-send of a stamp already held changes nothing."""

    def __init__(self) -> None:
        self.runs: list[list[int]] = []

    def __contains__(self, stamp: int) -> bool:
        return any(first <= stamp <= last and (stamp == first or (step and (stamp - first) % step == 0))
                   for first, last, step in self.runs)

    def add(self, stamp: int) -> None:
        if self.runs:
            run = self.runs[-1]
            first, last, step = run
            if stamp == last:
                return
            if step == 0 and stamp > last:
                run[1], run[2] = stamp, stamp - last
                return
            if stamp == last + step:
                run[1] = stamp
                return
        if stamp not in self:   # out of order, or after a hole: a run of its own
            self.runs.append([stamp, stamp, 0])

    def present(self, want: range) -> np.ndarray:
        """Which stamps of the evenly spaced ``want`` are held (a boolean per stamp)."""
        have = np.zeros(len(want), dtype=bool)
        for first, last, step in self.runs:
            if step and step % want.step == 0 and (first - want.start) % want.step == 0:   # on want's lattice
                stride = step // want.step
                lo, hi = (first - want.start) // want.step, (last - want.start) // want.step
                if lo < 0:   # the run starts before want: its first member at or after want's start
                    lo += (-lo + stride - 1) // stride * stride
                hi = min(hi, len(want) - 1)
                if lo <= hi:
                    have[lo:hi + 1:stride] = True
                continue
            for stamp in (range(first, last + 1, step) if step else (first,)):
                if want.start <= stamp < want.stop and (stamp - want.start) % want.step == 0:
                    have[(stamp - want.start) // want.step] = True
        return have


class Tally:
    """Messages written per topic, the header stamps of the topics whose expected count is known
    (:data:`STAMPED`, as :class:`StampSet`), and the newest of each: bounded by the holes, not by
    the length of the run."""

    def __init__(self):
        self.messages: Counter[str] = Counter()
        self.stamps: dict[str, StampSet] = defaultdict(StampSet)
        self.newest: dict[str, int] = {}

    def add(self, topic: str, data: bytes) -> None:
        """One message as written (CDR): counted, and its header stamp kept for a :data:`STAMPED` topic."""
        self.messages[topic] += 1
        if topic in STAMPED:
            stamp = header_stamp_ns(data)
            self.stamps[topic].add(stamp)
            if stamp > self.newest.get(topic, -1):
                self.newest[topic] = stamp


def _expected_stamps(topic: str, steps: int, period_ns: int, window: int, decimation: int,
                     signals: bool) -> range | None:
    """The stamps (ns) ``topic`` must hold after ``steps`` periods; None when no count is known."""
    if topic in ("/joint_states", "/plant/true_joint_states"):
        return range(0, (steps + 1) * period_ns, period_ns)
    if topic == "/joint_commands":
        return range(0, steps * period_ns, period_ns)
    if topic == "/reference" and window > 0:
        return range(0, max(steps, 1) * period_ns, window * period_ns)
    if topic == "/controller/tracking_error" and signals and decimation > 0:
        return range((decimation - 1) * period_ns, steps * period_ns, decimation * period_ns)
    return None


def completeness(tally: Tally, steps: int | None, period_s: float | None, mode: str | None,
                 window: int = 0, decimation: int = 0, signals: bool = False) -> dict:
    """Per topic ``{"messages", "expected", "recorded", "missing", "first_missing"}`` (seconds), and
    ``complete`` over all topics with a known count. Without the plant's ``steps`` (its last status
    was not recorded) or the control period, nothing is expected: ``known`` is false and says why."""
    topics: dict[str, dict] = {}
    known = steps is not None and bool(period_s)
    period_ns = round(period_s * 1e9) if period_s else 0
    for topic in sorted(set(tally.messages) | ({t for t in STAMPED[:-1] if t != "/plant/true_joint_states"}
                                               if known else set())):
        entry = {"messages": tally.messages.get(topic, 0), "expected": None, "recorded": None, "missing": None,
                 "first_missing": None}
        want = _expected_stamps(topic, steps, period_ns, window, decimation, signals) if known else None
        if want is not None:
            have = tally.stamps[topic].present(want) if topic in tally.stamps else np.zeros(len(want), bool)
            absent = np.flatnonzero(~have)
            entry.update(expected=len(want), recorded=len(want) - len(absent), missing=len(absent),
                         first_missing=ns_to_seconds(want[absent[0]]) if len(absent) else None)
        topics[topic] = entry
    complete = all(e["missing"] in (None, 0) for e in topics.values())
    why = "" if known else "the plant's last run status (steps) or the control period was not recorded"
    return {"mode": mode, "steps": steps, "known": known, "complete": known and complete, "why_unknown": why or None,
            "topics": topics}


def holes(report: dict) -> list[str]:
    """One line per topic with missing messages: the topic, how many of how many, the first missing."""
    return [f"{topic}: {e['recorded']} of {e['expected']} recorded, first missing at t={e['first_missing']:.6g} s"
            for topic, e in report.get("topics", {}).items() if e.get("missing")]


def run_status_values(statuses) -> dict[str, str] | None:
    """The values of the ``plant: run`` status among a DiagnosticArray's statuses (None: not there)."""
    for status in statuses:
        if status.name == "plant: run":
            return {kv.key: kv.value for kv in status.values}
    return None


def run_completeness(tally: Tally, run_values: dict[str, str] | None, params: dict[str, dict]) -> dict:
    """:func:`completeness` from the plant's last ``plant: run`` status values (``steps``, ``mode``,
    ``state``) and the nodes' parameters by node name (``/plant``, ``/trajectory``, ``/controller``): what
    the recorder stores at the end of its bag, and what ``report`` recounts from the bag's messages. A run
    not done at the bag's end is expected up to the bag's newest state."""
    steps = int(run_values["steps"]) if run_values and "steps" in run_values else None
    mode = run_values.get("mode") if run_values else None
    plant, trajectory = params.get("/plant", {}), params.get("/trajectory", {})
    controller = params.get("/controller", {})
    period = plant.get("control_period") or controller.get("control_period")
    newest = tally.newest.get("/joint_states")
    if steps is not None and period and newest is not None and (run_values or {}).get("state") != "done":
        # a recording that stopped while the run went on ends at its newest state: the states after it are
        # not holes (a dead recorder's, or one stopped first); a run that is done must be there whole
        steps = min(steps, int(round(newest / (period * 1e9))))
    window = window_periods(trajectory["horizon"], trajectory["control_period"]) if "horizon" in trajectory else 0
    return completeness(tally, steps, period, mode, window, int(controller.get("signal_decimation", 0)),
                        bool(controller.get("publish_signals")))


def disagreement(stored: dict, recounted: dict) -> list[str]:
    """Where a bag's stored completeness record says other than its messages (a changed bag): one
    line per topic."""
    out = []
    if stored.get("steps") != recounted.get("steps"):
        out.append(f"the record says {stored.get('steps')} steps, the bag's last run status {recounted.get('steps')}")
    for topic, entry in stored.get("topics", {}).items():
        now = recounted.get("topics", {}).get(topic, {"messages": 0, "recorded": None})
        for key in ("messages", "recorded"):
            if entry.get(key) != now.get(key):
                out.append(f"{topic}: the record says {entry.get(key)} {key}, the bag holds {now.get(key)}")
                break
    return out

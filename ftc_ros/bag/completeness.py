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
"""

from __future__ import annotations

from collections import Counter, defaultdict

from ..wire.cdr import header_stamp_ns
from ..wire.timebase import ns_to_seconds

STAMPED = ("/joint_states", "/plant/true_joint_states", "/joint_commands", "/reference",
           "/controller/tracking_error")


class Tally:
    """Messages written per topic, the header stamps of the topics whose expected count is known
    (:data:`STAMPED`), and the newest of each."""

    def __init__(self):
        self.messages: Counter[str] = Counter()
        self.stamps: dict[str, set[int]] = defaultdict(set)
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
            have = tally.stamps.get(topic, set())
            absent = [s for s in want if s not in have]
            entry.update(expected=len(want), recorded=len(want) - len(absent), missing=len(absent),
                         first_missing=ns_to_seconds(absent[0]) if absent else None)
        topics[topic] = entry
    complete = all(e["missing"] in (None, 0) for e in topics.values())
    why = "" if known else "the plant's last run status (steps) or the control period was not recorded"
    return {"mode": mode, "steps": steps, "known": known, "complete": known and complete, "why_unknown": why or None,
            "topics": topics}


def holes(report: dict) -> list[str]:
    """One line per topic with missing messages: the topic, how many of how many, the first missing."""
    return [f"{topic}: {e['recorded']} of {e['expected']} recorded, first missing at t={e['first_missing']:.6g} s"
            for topic, e in report.get("topics", {}).items() if e.get("missing")]

"""A lossy link between plant and controller (no ROS): delay, loss, and in real time jitter,
duplication and reordering, per direction, seeded.

In lockstep the link counts in control periods so that a run stays deterministic and equal to
``ftc-ros simulate``: the controller answering the state of sample k sees the measurement of
sample k - ``state_delay_periods`` (the stamp stays k's, so the plant's lockstep gate still pairs
the answer with its state), and the plant at sample k applies the torque computed
``command_delay_periods`` samples earlier (zero torque before the first arrives). A lost state
leaves the controller with the last measurement it had; a lost command leaves the plant with the
last torque it had (a zero-order hold, as a fieldbus master would). Draws of sample k come from a
generator seeded with (``link.seed``, direction, k).

In real time (``link_node`` with ``link.mode: realtime``) each message is released after
``*_delay`` s plus a uniform jitter in [0, ``jitter``] (which reorders messages whose jitter
exceeds their spacing), lost with probability ``*_drop``, sent twice with probability
``duplicate``, and swapped with the next one with probability ``reorder``.
"""

from __future__ import annotations

import heapq
import itertools
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..params.link import check_link

_PERIODS = "an integer in 0..10000"
#: The /link node's ``link.*``, declared here with the link they configure (folded into its schema).
@dataclass
class LockstepLink:
    """The link in control periods: what the controller sees of state k, what the plant gets at k."""

    state_delay: int = 0
    command_delay: int = 0
    state_drop: float = 0.0
    command_drop: float = 0.0
    seed: int = 0

    def __post_init__(self):
        self.reset()

    def reset(self) -> None:
        """Forget what was seen and applied: a new run."""
        self.states: dict[int, tuple[np.ndarray, np.ndarray]] = {}   # sample -> (q, q_dot) as sent
        self.seen: dict[int, tuple[np.ndarray, np.ndarray]] = {}     # sample -> what the controller got
        self.commands: dict[int, np.ndarray] = {}
        self.applied: dict[int, np.ndarray] = {}

    @property
    def active(self) -> bool:
        """Whether the link delays or loses anything (else it is not in the loop)."""
        return bool(self.state_delay or self.command_delay or self.state_drop or self.command_drop)

    def _lost(self, direction: int, k: int, p: float) -> bool:
        return p > 0 and np.random.default_rng([self.seed, direction, k]).random() < p

    def state(self, k: int, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The measurement the controller gets with the state of sample k (idempotent per k)."""
        if k in self.seen:
            return self.seen[k]
        self.states[k] = (np.asarray(q, float).copy(), np.asarray(qd, float).copy())
        source = max(min(self.states), k - self.state_delay)   # the oldest it has (a link started late)
        out = self.states[source]
        if k - 1 in self.seen and self._lost(0, k, self.state_drop):
            out = self.seen[k - 1]
        self.seen[k] = out
        self._forget(k)
        return out

    def command(self, k: int, tau: np.ndarray) -> np.ndarray:
        """The torque the plant applies at sample k, for the controller's answer ``tau`` to k."""
        if k in self.applied:
            return self.applied[k]
        self.commands[k] = np.asarray(tau, float).copy()
        source = k - self.command_delay
        out = self.commands[source] if source in self.commands else np.zeros_like(self.commands[k])
        if k - 1 in self.applied and self._lost(1, k, self.command_drop):
            out = self.applied[k - 1]
        self.applied[k] = out
        self._forget(k)
        return out

    def _forget(self, k: int) -> None:
        keep = max(self.state_delay, self.command_delay) + 2
        for box in (self.states, self.seen, self.commands, self.applied):
            for old in [i for i in box if i < k - keep]:
                del box[old]


def link_from_params(flat: dict[str, Any]) -> LockstepLink | None:
    """The lockstep link of ``link.*`` (None when it changes nothing)."""
    p = check_link(flat)
    link = LockstepLink(p["link.state_delay_periods"], p["link.command_delay_periods"], float(p["link.state_drop"]),
                        float(p["link.command_drop"]), p["link.seed"])
    return link if link.active else None


class RealtimeLink:
    """A network in real time (no ROS): each message is lost with probability ``drop``, held back
    until the next one of its kind with probability ``reorder``, sent twice with probability
    ``duplicate``, and delivered ``delay`` + uniform(0, ``jitter``) seconds after it was offered.

    The clock (``clock() -> seconds``) and the random source (a numpy ``Generator``) are injected, so
    the schedule is testable without ROS or waiting; ``link_node`` gives it the monotonic clock and
    a generator seeded by ``link.seed``. Items are opaque (the node passes (publisher, message)).
    """

    def __init__(self, params: dict, rng: np.random.Generator, clock=time.monotonic):
        self.p, self.rng, self.clock = params, rng, clock
        self.queue: list = []                      # (release time, seq, item)
        self.seq = itertools.count()
        self.held: dict[str, tuple] = {}           # reorder: an item waiting for the next one of its kind

    def offer(self, kind: str, item, delay: float, drop: float) -> None:
        """Take one message of ``kind`` ("state" or "command") into the link."""
        if self.rng.random() < drop:
            return
        if self.rng.random() < self.p["link.reorder"] and kind not in self.held:
            self.held[kind] = (item, delay)      # goes out after the next one of its kind
            return
        copies = 2 if self.rng.random() < self.p["link.duplicate"] else 1
        items = [(item, delay)] * copies
        if kind in self.held:
            items.append(self.held.pop(kind))
        now = self.clock()
        for item_, delay_ in items:
            release = now + delay_ + self.rng.uniform(0.0, self.p["link.jitter"])
            heapq.heappush(self.queue, (release, next(self.seq), item_))

    def due(self) -> list:
        """The items whose delivery time has come, in delivery order."""
        now, out = self.clock(), []
        while self.queue and self.queue[0][0] <= now:
            out.append(heapq.heappop(self.queue)[2])
        return out

"""The plant's side of the loop over messages, without ROS: two drivers of one :class:`PlantRun`.

:class:`LockstepLoop` steps once per command that answers the state sent, re-sends an unanswered state
each wall-clock tick, calls a long silence a stall and lets the :class:`LockstepGate` defer a state
while the recorder is behind or the pace says wait. :class:`RealtimeLoop` steps the periods the wall
clock makes due and holds the newest command. Both start once ``/joint_states`` has its subscribers.
The node around them (a :class:`PlantPort`) receives messages, answers the graph's questions and
sends what the loop asks for; a test drives a loop with a fake port.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Protocol

from ..wire.messages import Command
from ..wire.timebase import ns_to_seconds
from ..wire.topics import RECORDER_PROGRESS
from .plant_run import LockstepGate, LockstepRun, PlantRun, RealtimeRun
from .plant_watch import STALLED, Idle, IdleWatch, LateShare, why_silent
from .timeline import Timeline

RECORDER_WAIT_S = 0.01   # lockstep: the spin's timeout while a state waits for the recorder's acknowledgement


class PlantPort(Protocol):
    """What a loop needs of the node around it."""

    def subscriber_count(self) -> int:
        """The subscriptions /joint_states has now."""

    def count_publishers(self, topic: str) -> int:
        """The publishers of ``topic`` on the graph now."""

    def note_publishers(self) -> None:
        """Look at the publishers of commands (the run's one-owner rule) and of states."""

    def publish_state(self, with_clock: bool = False) -> None:
        """Send the plant's current state (with /clock when asked)."""

    def finish(self) -> None:
        """The run is over: its summary and final status."""

    def on_run_event(self, level: str, text: str) -> None:
        """Say what happened (``info``, ``warning``, ``error``)."""


class PlantLoop:
    """What both drivers share: the start, the run's end, the refusals."""

    lockstep = False

    def __init__(self, run: PlantRun, port: PlantPort, wait_for: int, command_topic: str,
                 timeline: Timeline | None = None, wall: Callable[[], float] = time.monotonic):
        self.run, self.port, self.wait_for, self.topic, self.wall = run, port, int(wait_for), command_topic, wall
        self.timeline = timeline or Timeline("plant")
        self.idle = IdleWatch(self.lockstep)
        self.started = False

    @property
    def deferred(self) -> bool:
        return False

    def start(self) -> None:
        """The first state goes out once /joint_states has ``wait_for`` subscribers."""
        if self.started or self.port.subscriber_count() < self.wait_for:
            return
        self.started = True
        self.port.note_publishers()
        self._starting()
        self.port.publish_state()

    def _starting(self) -> None:
        """Just before the first state goes out."""

    def refused(self, text: str) -> None:
        """A command that could not be taken: counted, and said with the count so far."""
        self.run.refuse()
        self.port.on_run_event("warning", f"{text} (refused so far: {self.run.counts['refused']})")

    def stepped(self) -> None:
        """After a step: the new state out, and at ``duration`` the end."""
        self.port.publish_state()
        if self.run.done:
            self.port.finish()

    def done(self) -> bool:
        """The run is over (and whatever must have its last state has it)."""
        return self.run.done

    def acknowledged(self, stamp_ns: int) -> None:
        """A recorder has written every state up to ``stamp_ns`` (only the lockstep gate waits for one)."""

    def tick(self) -> None:
        """The wall-clock tick (``republish_period``): start when the subscribers are there, and the
        driver's own (:class:`~ftc_ros.run.plant_watch.IdleWatch`)."""
        if self.run.done:
            return
        action = self.idle.tick(self.run.plant.k, self.started, self.deferred, self.run.phase)
        if action is Idle.START:
            self.start()
        else:
            self._tick(action)

    def _tick(self, action: Idle) -> None:
        raise NotImplementedError

    def second(self) -> None:
        """Once a wall second."""


class LockstepLoop(PlantLoop):
    """One period per command answering the state sent; the gate decides when the next state goes out."""

    lockstep = True

    def __init__(self, run: LockstepRun, gate: LockstepGate, *args, **kwargs):
        super().__init__(run, *args, **kwargs)
        self.gate = gate

    @property
    def deferred(self) -> bool:
        return self.gate.deferred

    def _starting(self) -> None:
        self.gate.start(self.wall(), self.port.count_publishers(RECORDER_PROGRESS) > 0)

    def command(self, cmd: Command) -> None:
        """A checked command: a step when it answers the state sent (before the start: none)."""
        if not self.started:
            return
        mark = self.timeline.mark
        mark("p_checked")
        if self.run.offer(cmd):
            mark("p_stepped")
            if self.run.done or not self.gate.defers(self.run.plant.k, self.wall()):
                self.stepped()
            mark("p_out")

    def release(self) -> None:
        """The state the gate deferred, once the recorder has caught up and the pace allows."""
        if self.gate.release(self.run.plant.k, self.wall()):
            self.port.publish_state()

    def acknowledged(self, stamp_ns: int) -> None:
        """A recorder has written every state up to ``stamp_ns``."""
        self.gate.acknowledged(stamp_ns)
        self.release()

    def poll(self) -> float:
        """Between events: seconds to wait. A state deferred for the pace is due at a wall time; one deferred
        for the recorder waits for its acknowledgement, an event that wakes the spin (no busy wait)."""
        if not self.gate.deferred:
            return 0.1
        self.release()
        if not self.gate.deferred:
            return 0.0
        return self.gate.wait_s(self.run.plant.k, self.wall()) or RECORDER_WAIT_S

    def done(self) -> bool:
        """Over, and a recorder in the gate has the last state (or 10 s of wall time have passed waiting)."""
        return self.run.done and self.gate.has_last(self.run.plant.k, self.wall())

    def _tick(self, action: Idle) -> None:
        """Deferred: is the recorder still there? Unanswered for a period: re-send it with /clock (a late,
        restarted or missed node gets it); silent for long: a stall, the arm held and why said."""
        if action is Idle.RECORDER:
            self._recorder_alive()
        elif action is Idle.RESEND:
            if self.idle.stalled(self.run):
                count = self.port.count_publishers
                missing = why_silent(self.topic, count(self.topic), count("/reference"))
                self.run.hold(f"{STALLED} at t={self.run.plant.time:g} s ({missing})")
            self.port.publish_state(with_clock=True)

    def _recorder_alive(self) -> None:
        """A recorder the gate waits for that has left the graph is waited for no more (said once)."""
        if self.gate.waits_for_recorder and self.port.count_publishers(RECORDER_PROGRESS) == 0:
            self.gate.recorder_gone()
            self.port.on_run_event("warning", f"t={self.run.plant.time:g} s: the recorder left the graph; the "
                                              "lockstep loop no longer waits for it (its bag ends here)")
            self.release()


class RealtimeLoop(PlantLoop):
    """The wall clock makes periods due; the newest command is held over them."""

    run: RealtimeRun

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.period = ns_to_seconds(self.run.plant.period_ns)
        self.late = LateShare(self.period)

    def command(self, cmd: Command) -> None:
        """A checked command: held from the next period on (the run's rules decide)."""
        self.run.offer(cmd)

    def poll(self) -> float:
        """Called by the spin loop between events: step when periods are due; seconds to wait."""
        if self.started and self.run.tick():
            self.stepped()
        deadline = self.run.next_deadline()
        return self.period if deadline is None else max(0.0, deadline - time.perf_counter())

    def _tick(self, action: Idle) -> None:
        """Waiting for a first command: the state again."""
        if action is Idle.SEND:
            self.port.publish_state()

    def second(self) -> None:
        """Warn when more than 5 % of the last second's periods were stepped late."""
        late = self.late.warning(self.run.counts["deadline_misses"], self.run.plant.k + self.run.slipped_periods)
        if late:
            self.port.on_run_event("warning", late)

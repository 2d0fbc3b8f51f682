"""What the plant decides between messages, as plain objects (no ROS): when a wall-clock tick starts the
run, re-sends a state or calls a stall (:class:`IdleWatch`), when ``/fault_status`` goes out
(:class:`StatusPacer`), how often a kind of warning is said (:class:`Throttle`), when a realtime loop is
too late (:class:`LateShare`) and what the encoders read for a sample (:class:`EncoderView`). The plant
node calls these and turns their answers into messages and log lines.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np

from ..arm.plant import Plant
from .plant_run import Phase, PlantRun

STATUS_PERIOD_S = 0.1   # /fault_status at least at 10 Hz of sim time ...
STATUS_WALL_S = 1.0     # ... and at 1 Hz of wall time (a held plant's sim time stands still)
WARN_EVERY_S = 2.0      # a kind of run event is logged at most this often
STALL_TICKS = 5         # lockstep: idle periods (republish_period each) without an answer before a stall is said
LATE_SHARE = 0.05       # realtime: a second with more periods stepped late than this is warned of
STALLED = "no command for the state"   # the hold reason of a stall (time stands still meanwhile)


class Idle(StrEnum):
    """What a wall-clock tick without a step asks of the plant node."""

    NOTHING = "nothing"
    START = "start"          # not started: publish the first state once the subscribers are there
    RECORDER = "recorder"    # the gate holds the state: is the recorder it waits for still there?
    RESEND = "resend"        # lockstep, unanswered for a whole period: re-send the state with /clock
    SEND = "send"            # realtime, waiting for a first command: send the state again


class IdleWatch:
    """The plant's wall-clock tick (every ``republish_period``). In lockstep an unanswered state is
    re-sent each tick (a late, restarted or missed controller or trajectory gets it); only a silence of
    ``STALL_TICKS`` ticks is a stall worth saying: on a busy machine a controller that is alive can take a
    few hundred ms to answer."""

    def __init__(self, lockstep: bool, stall_ticks: int = STALL_TICKS):
        self.lockstep, self.stall_ticks = lockstep, stall_ticks
        self.k_at_tick = -1
        self.silent = 0   # ticks in a row without a step

    def tick(self, k: int, started: bool, deferred: bool, phase: Phase) -> Idle:
        """The action for this tick at sample ``k``."""
        if k != self.k_at_tick:
            self.silent = 0
        action = Idle.NOTHING
        if not started:
            action = Idle.START
        elif deferred:   # the gate holds the state: not a stall of the controller
            action = Idle.RECORDER
        elif self.lockstep and k == self.k_at_tick:
            self.silent += 1
            action = Idle.RESEND
        elif not self.lockstep and phase is Phase.WAITING:
            action = Idle.SEND
        self.k_at_tick = k
        return action

    def stalled(self, run: PlantRun) -> bool:
        """A stall to say (and hold for): the silence is long enough and nothing else holds the arm."""
        return self.silent >= self.stall_ticks and (run.phase is Phase.RUNNING or run.hold_reason.startswith(STALLED))


def why_silent(topic: str, command_publishers: int, reference_publishers: int) -> str:
    """Why nobody answers, from the graph's counts. A killed node stays in the graph until its DDS lease
    runs out (seconds), so the reason is refined while the stall lasts."""
    if command_publishers == 0:
        return f"no publisher of {topic}: controller gone?"
    if reference_publishers == 0:
        return "/reference has no publisher: trajectory gone? The controller waits for its reference"
    return "the controller is on the graph but has not answered: a busy machine, or it waits for its reference"


def status_key(plant: Plant, run: PlantRun) -> tuple:
    """What makes /fault_status change: the faults' onsets, the run's phase and hold, the models in place."""
    t, faults = plant.time, plant.faults   # evaluated every step: only the onsets, not the fault signals
    return (tuple(f.active(t) for f in (*faults.faults, *faults.locks)), run.phase, run.hold_reason,
            id(plant.faults), plant.uncertainty is None)


class StatusPacer:
    """When ``/fault_status`` goes out: on a change of :func:`status_key`, every ``every`` samples (0.1 s of
    sim time), soon after a run event (at most every 0.1 s of wall time) and at least once a wall second."""

    def __init__(self, every: int):
        self.every, self.key, self.dirty, self.last_wall = every, None, False, 0.0

    def at_step(self, k: int, key: tuple, force: bool = False) -> bool:
        """After a published state: due?"""
        if force or self.dirty or key != self.key or k % self.every == 0:
            self.key = key
            return True
        return False

    def at_event(self, now: float) -> bool:
        """After a run event (it marks the status as owed): due now?"""
        self.dirty = True
        return now - self.last_wall >= STATUS_PERIOD_S

    def at_second(self, now: float) -> bool:
        """On the wall-second timer (also while held): due?"""
        return now - self.last_wall >= 0.5 * STATUS_WALL_S or self.dirty

    def sent(self, now: float) -> None:
        self.dirty, self.last_wall = False, now

    def forget(self) -> None:
        """The models changed: the next state's status goes out whatever its key."""
        self.key = None


class Throttle:
    """Each kind of message (its text without the ``t=... s:`` prefix, first 24 characters) at most once
    every ``every`` seconds: a flapping brake is a line or two, not one per period."""

    def __init__(self, every: float = WARN_EVERY_S):
        self.every, self.last = every, {}

    def allows(self, text: str, now: float) -> bool:
        kind = text.split(" s: ", 1)[-1][:24]
        if now - self.last.get(kind, -1e9) < self.every:
            return False
        self.last[kind] = now
        return True


class LateShare:
    """Realtime: the share of the last second's periods stepped late, said when over ``LATE_SHARE``."""

    def __init__(self, period: float):
        self.period, self.before = period, (0, 0)

    def warning(self, misses: int, periods: int) -> str | None:
        """From the run's running totals of late and elapsed periods; None when the second was on time."""
        d_miss, d_periods = misses - self.before[0], periods - self.before[1]
        self.before = (misses, periods)
        if d_periods <= 0 or d_miss <= LATE_SHARE * d_periods:
            return None
        return (f"realtime: {d_miss / d_periods:.0%} of the last second's periods were stepped late ({d_miss} of "
                f"{d_periods}): the loop cannot keep up with {1 / self.period:g} Hz here")


class EncoderView:
    """What the encoders (``arm.sensors``) report for the plant's current sample: measured once per sample,
    so a re-sent state measures nothing new. ``sensor`` None: the true state."""

    def __init__(self, sensor):
        self.sensor, self.k, self.q, self.qd = sensor, -1, None, None

    def read(self, plant: Plant) -> tuple[np.ndarray, np.ndarray]:
        if self.sensor is None:
            return plant.q, plant.qd
        if self.k != plant.k:
            self.k = plant.k
            self.q, self.qd = self.sensor.measure(plant.k, plant.time, plant.q, plant.qd)
        return self.q, self.qd

"""The plant's run without ROS: a state machine around :class:`~ftc_ros.arm.plant.Plant` (Eq. 3).

Phases: ``waiting`` (for the first command), ``running``, ``held`` (with a reason: the brake
holds the arm still, velocity zero) and ``done`` (``duration`` of sim time reached). One plant
step (:meth:`PlantRun._advance`, with :func:`safety_brake`) under two drivers, chosen by ``mode``
(:func:`plant_run`):

- :class:`LockstepRun` (``lockstep``): one control period per command that answers the current state (its
  stamp is the state's stamp). Deterministic: the plant node's numbers are ``ftc-ros simulate``'s.
- :class:`RealtimeRun` (``realtime``): control periods fall due on the wall clock; the newest command that answers a
  state the plant sent is held (zero-order hold); without a command for ``command_timeout``
  the brake holds the arm while time goes on.

Rules for commands (each counted in :meth:`PlantRun.summary`, never logged per message):

- *stamps*: a command for a stamp the run already answered is a ``duplicate``; one for an
  older stamp, or (realtime) for a stamp the plant never sent, is ``stale``; one for a stamp
  ahead of the state is ``future``. None of them is applied.
- *sources*: the run follows one sender (``Command.source``, the command's frame_id). It adopts
  the first sender it hears; commands of any other sender are counted as ``foreign`` and not
  applied, until the followed sender has been silent for ``source_timeout`` wall seconds; then
  the next sender that answers is followed (a restarted controller takes over).
- *one owner*: a frame_id can be copied and DDS names no sender, so the caller also tells the
  run who publishes the command topic (:meth:`PlantRun.contest`). While more than one publisher
  is matched, no command is applied at all (counted ``contested``): lockstep time stands still,
  realtime brakes. A stranger can stop the arm this way, never steer it. Once one publisher
  remains, commands are taken again after ``source_timeout`` (lockstep) or ``command_timeout``
  (realtime) of wall time.

Safety brake: a control period whose integration leaves the finite numbers or the sane range
(:class:`SafeRange`: positions beyond the joint limits by far, velocities far beyond the
URDF's) is not kept: the arm stays where it was, velocity zero, and the run is ``held`` with
the reason until a period integrates sanely again. :func:`safety_brake` is that rule for every
driver: the nodes' runs, ``simulate`` and a batch's rows (:mod:`~ftc_ros.run.closed_loop`).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Protocol

import numpy as np

from ..arm.plant import OnePlant, Plant
from ..params.schema import POSITION_MARGIN, VELOCITY_FACTOR
from ..wire.messages import Command
from ..wire.timebase import ns_to_seconds, seconds_to_ns

POLICIES = ("slip", "catch_up")   # realtime: what a late plant does with the periods it missed
SENT_KEEP = 256               # realtime: states remembered for latency and stale-stamp checks
Event = Callable[[str, str], None]   # (level "info" | "warning" | "error", text)


class Phase(StrEnum):
    """The phases of a plant run (see the module docstring)."""
    WAITING = "waiting"
    RUNNING = "running"
    HELD = "held"
    DONE = "done"


@dataclass(frozen=True)
class SafeRange:
    """Where a simulated arm may physically be: q in [lower, upper], |q_dot| <= velocity (n,)."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    POSITION_MARGIN = POSITION_MARGIN   # declared with safety.position_margin (params.schema)
    VELOCITY_FACTOR = VELOCITY_FACTOR

    @classmethod
    def from_limits(cls, lower, upper, velocity, position_margin: float = POSITION_MARGIN,
                    velocity_factor: float = VELOCITY_FACTOR) -> SafeRange:
        """Joint limits widened by ``position_margin`` rad, velocity limits times ``velocity_factor``.

        Infinite or missing limits (continuous joints) become 1e6 rad and 1e6 rad/s: finite,
        so that one comparison also catches NaN and infinity.
        """
        def finite(a, fill):
            a = np.asarray(a, float)
            return np.where(np.isfinite(a) & (np.abs(a) < 1e6), a, fill)
        vel = finite(velocity, 1e5)
        vel = np.where(vel > 0, vel, 1e5)
        return cls(finite(lower, -1e6) - position_margin, finite(upper, 1e6) + position_margin,
                   vel * velocity_factor)

    @classmethod
    def stack(cls, ranges: list[SafeRange]) -> SafeRange:
        """The ranges of B runs as one of (B, n) arrays, for :meth:`sane` over a batch's rows."""
        return cls(*(np.stack([getattr(r, f) for r in ranges]) for f in ("lower", "upper", "velocity")))

    def inside(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Per coordinate, (n,) or (B, n): whether the position and the velocity are in the range (NaN and
        infinity fail every comparison): the one rule of the safety brake."""
        return (q >= self.lower) & (q <= self.upper) & (np.abs(qd) <= self.velocity)

    def sane(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray | np.bool_:
        """Whether the state (n,), or each row of (B, n), is in the range (:meth:`inside` for every joint)."""
        return self.inside(q, qd).all(axis=-1)

    def violation(self, q: np.ndarray, qd: np.ndarray) -> str | None:
        """None when sane, else what is wrong."""
        if self.sane(q, qd):
            return None
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            return "integration diverged (non-finite state)"
        bad_q = np.flatnonzero((q < self.lower) | (q > self.upper))
        if bad_q.size:
            j = int(bad_q[0])
            return (f"joint {j + 1} position {q[j]:.4g} rad left the sane range "
                    f"[{self.lower[j]:.4g}, {self.upper[j]:.4g}]")
        j = int(np.flatnonzero(np.abs(qd) > self.velocity)[0])
        return f"joint {j + 1} velocity {qd[j]:.4g} rad/s beyond {self.velocity[j]:.4g}"


class Rows(Protocol):
    """B plants seen as rows, (B, n) arrays (:class:`~ftc_ros.arm.plant.PlantBatch`, or one plant as
    :class:`~ftc_ros.arm.plant.OnePlant`): what the safety brake and the closed loop drive."""

    rows: int
    k: int

    @property
    def q(self) -> np.ndarray: ...

    @property
    def qd(self) -> np.ndarray: ...

    def advance(self, tau: np.ndarray) -> np.ndarray: ...

    def brake(self, rows: np.ndarray, q: np.ndarray) -> None: ...


def safety_brake(plants: Rows, runs: Sequence[PlantRun], q_before: np.ndarray, sent: np.ndarray,
                 safe: SafeRange | None = None) -> np.ndarray:
    """The safety brake, the one of every driver (the nodes' :class:`PlantRun`, ``simulate``, a batch):
    after a period stepped from ``q_before`` (B, n) under ``sent`` (B, n), each row whose state left the
    sane range (``safe``, (B, n); default the one run's own) is put back, velocity zero, and its run
    counts it and holds; a row that stayed sane runs (a hold is over). Returns the rows braked (B,)."""
    safe = safe if safe is not None else runs[0].safe
    q, qd = plants.q, plants.qd
    inside = None if safe is None else safe.inside(q, qd)
    if (inside is None or inside.all()) and all(run.phase is Phase.RUNNING for run in runs):
        return np.zeros(len(runs), bool)   # the common period: every row sane and running
    sane = np.ones(len(runs), bool) if inside is None else inside.all(axis=-1)
    insane = ~sane
    for r, run in enumerate(runs):
        if insane[r]:
            run.braked(run.safe.violation(q[r], qd[r]), sent[r], k=plants.k)
        elif run.phase is not Phase.RUNNING:
            run.stepped_sane(k=plants.k)
    if insane.any():
        plants.brake(insane, q_before)
    return insane


class PlantRun:
    """What both drivers of a plant share (:class:`LockstepRun`, :class:`RealtimeRun`; see the module
    docstring for the rules): phases, counters, the sources followed, one owner of the command topic,
    and the plant step with the safety brake."""

    COUNTERS = ("refused", "stale", "future", "duplicate", "foreign", "contested", "brake_steps", "deadline_misses",
                "answered_in_period", "unstamped_repeat")
    mode = ""

    def __init__(self, plant: Plant, duration: float = 0.0, command_timeout: float = 0.05,
                 safe: SafeRange | None = None, source_timeout: float = 0.2, on_event: Event | None = None,
                 clock: Callable[[], float] = time.perf_counter):
        self.plant, self.clock = plant, clock
        self.duration_ns = seconds_to_ns(duration)
        self.command_timeout, self.source_timeout = command_timeout, source_timeout
        self.safe = safe
        self.on_event = on_event or (lambda level, text: None)
        self.phase, self.hold_reason = Phase.WAITING, "waiting for the first command"
        self.tau = np.zeros(plant.n)
        self.counts = dict.fromkeys(self.COUNTERS, 0)
        self.source: str | None = None
        self.source_wall = 0.0
        self.foreign_sources: set[str] = set()
        self.contested_by: list[str] = []   # the publishers of the command topic while more than one
        self.resume_wall = 0.0              # commands are taken again from this wall time
        self.answered_ns = -1            # newest stamp whose command was applied
        self.last_command_wall = 0.0
        self.wall_start: float | None = None
        self.wall_end: float | None = None

    # ----- state ----------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        """Whether the run reached ``duration``."""
        return self.phase is Phase.DONE

    @property
    def holding(self) -> bool:
        """True while the actuators deliver nothing (before the first command, brake on)."""
        return self.phase in (Phase.WAITING, Phase.HELD)

    def delivered(self) -> np.ndarray:
        """Torque the actuators deliver at the current sample (Eq. 2), zero while holding."""
        if self.holding:
            return np.zeros(self.plant.n)
        return self.plant.delivered(self.plant.time, self.tau)

    def hold(self, reason: str) -> None:
        """Enter (or stay in) ``held`` with ``reason``; says so when the reason changes."""
        if self.phase is Phase.DONE:
            return
        if self.phase is not Phase.HELD or reason != self.hold_reason:
            self.on_event("warning", f"t={self.plant.time:g} s: brake: {reason}")
        self.phase, self.hold_reason = Phase.HELD, reason

    def _release(self) -> None:
        if self.phase is Phase.HELD:
            self.on_event("info", f"t={self.plant.time:g} s: brake released ({self.hold_reason} is over)")
        if self.phase is not Phase.DONE:
            self.phase, self.hold_reason = Phase.RUNNING, ""

    def set_duration(self, duration: float) -> None:
        """Stop at sim time ``duration`` (0: never); changeable while running."""
        self.duration_ns = seconds_to_ns(duration)

    def set_safe_range(self, safe: SafeRange | None) -> None:
        """The safety brake's range from the next period on (a ``safety.*`` change)."""
        self.safe = safe

    # ----- commands -------------------------------------------------------------------------
    def refuse(self) -> None:
        """Count a command that could not be decoded or checked (the caller says why)."""
        self.counts["refused"] += 1

    @property
    def contest_reason(self) -> str:
        """The brake's reason while more than one publisher of commands is matched."""
        return f"{len(self.contested_by)} publishers of commands, none followed"

    @property
    def resume_delay(self) -> float:
        """Wall seconds after one publisher of commands remains before its commands are taken again."""
        return self.source_timeout

    def contest(self, publishers: list[str]) -> None:
        """The publishers of the command topic now (from the graph). More than one: no command is
        applied until one remains and :attr:`resume_delay` has passed; said once per episode, with who is there."""
        now = self.clock()
        if len(publishers) > 1:
            if not self.contested_by:
                self.on_event("error", f"{len(publishers)} publishers of commands ({', '.join(publishers)}): no "
                                       "command is applied until one remains (the arm is held)")
                self.contested_by = list(publishers)
                if self.phase is not Phase.WAITING:   # before the first command nothing moves anyway
                    self.hold(self.contest_reason)
            self.contested_by = list(publishers)
            self.last_command_wall = -float("inf")   # realtime: the brake from the next period on
        elif self.contested_by:
            self.contested_by = []
            self.resume_wall = now + self.resume_delay
            self.on_event("warning", f"one publisher of commands again ({', '.join(publishers) or 'none'}): commands "
                                     f"are taken from {self.resume_wall - now:.2f} s on")

    def offer(self, cmd: Command) -> bool:
        """Take a checked command; True when the plant stepped (lockstep)."""
        if self.phase is Phase.DONE:
            return False
        now = self.clock()
        if self.contested_by or now < self.resume_wall:
            self.counts["contested"] += 1
            return False
        if not self._follows(cmd.source, now):
            return False
        return self._take(cmd, now)

    def _take(self, cmd: Command, now: float) -> bool:
        """A command of the followed source, by the driver's stamp rules; True when the plant stepped."""
        raise NotImplementedError

    def note_sent(self, stamp_ns: int) -> None:
        """The state stamped ``stamp_ns`` went out now (the realtime driver keeps it for its checks)."""

    def _follows(self, source: str, now: float) -> bool:
        if self.source is None or source == self.source:
            self.source, self.source_wall = source, now
            return True
        if now - self.source_wall > self.source_timeout:
            self.on_event("warning", f"following commands from {source!r} now ({self.source!r} has been silent "
                                     f"for {now - self.source_wall:.2f} s)")
            self.source, self.source_wall = source, now
            return True
        self.counts["foreign"] += 1
        if source not in self.foreign_sources and len(self.foreign_sources) < 16:
            self.foreign_sources.add(source)
            self.on_event("warning", f"a second publisher of commands ({source!r}) while following {self.source!r}: "
                                     "its commands are counted as foreign and not applied")
        return False

    def _stamp_rejected(self, stamp: int, current: int) -> None:
        if stamp == self.answered_ns:
            self.counts["duplicate"] += 1
        elif stamp > current:
            self.counts["future"] += 1
        else:
            self.counts["stale"] += 1

    # ----- stepping -------------------------------------------------------------------------
    def _advance(self) -> None:
        """One control period with ``self.tau``; the safety brake keeps an insane result out."""
        rows = OnePlant(self.plant)
        q_before = rows.q.copy()
        self.plant.advance(self.tau)
        safety_brake(rows, [self], q_before, self.tau[None])

    def driven(self, source: str, wall: float) -> None:
        """The run starts at ``wall`` following ``source``, for a driver that steps the plant itself (the
        closed loop in one process: :func:`safety_brake` tells it each period's outcome)."""
        self.source, self.source_wall, self.wall_start = source, wall, wall

    def stepped_sane(self, k: int | None = None) -> None:
        """The period just stepped (to sample ``k``, where the plant was stepped elsewhere: a batch) stayed in the
        safe range: the run is running (a hold of the brake is over)."""
        if k is not None:
            self.plant.k = k
        if self.phase is not Phase.RUNNING:
            self._release()

    def braked(self, problem: str, command: np.ndarray, k: int | None = None) -> None:
        """The period just stepped under ``command`` left the safe range (``problem``; the caller put the arm
        back): counted, and the arm held. ``k`` as in :meth:`stepped_sane`."""
        if k is not None:
            self.plant.k = k
        self.counts["brake_steps"] += 1
        self.hold(f"{problem} under command {np.round(command, 6).tolist()}; the arm is held")

    def _check_done(self, now: float) -> bool:
        if self.duration_ns > 0 and self.plant.time_ns >= self.duration_ns:
            self.phase, self.hold_reason, self.wall_end = Phase.DONE, "", now
            self.on_event("info", f"duration reached at t={self.plant.time:g} s after {self.plant.k} steps")
            return True
        return False

    # ----- report ---------------------------------------------------------------------------
    def summary(self) -> dict:
        """The run as data: phase, counters, timing (what /fault_status and the run summary say)."""
        end = self.wall_end if self.wall_end is not None else self.clock()
        wall = end - self.wall_start if self.wall_start is not None else 0.0
        steps = self.plant.k
        out = {"mode": self.mode, "integrator": self.plant.backend, "state": self.phase.value,
               "hold_reason": self.hold_reason,
               "time": self.plant.time, "steps": steps, **self.counts,
               "followed_source": self.source, "foreign_sources": sorted(self.foreign_sources),
               "contested_by": list(self.contested_by),
               "wall_s": wall, "steps_per_s": steps / wall if wall > 0 else None}
        if self.plant.saturation is not None:
            out.update(saturated_time_s=self.plant.saturated_periods * ns_to_seconds(self.plant.period_ns),
                       peak_demand_nm=self.plant.peak_demand.tolist(), effort_limits_nm=self.plant.saturation.tolist())
        return out


class LockstepRun(PlantRun):
    """The lockstep driver: one control period per command that answers the current state (its stamp is
    the state's stamp). Deterministic: ``ftc-ros simulate`` and the plant node give the same numbers."""

    mode = "lockstep"

    def _take(self, cmd: Command, now: float) -> bool:
        if cmd.stamp_ns != self.plant.time_ns:
            self._stamp_rejected(cmd.stamp_ns, self.plant.time_ns)
            return False
        if self.wall_start is None:
            self.wall_start = now
        self.tau, self.answered_ns = cmd.tau, cmd.stamp_ns
        self._advance()
        self._check_done(now)
        return True


class RealtimeRun(PlantRun):
    """The realtime driver: control periods fall due on the wall clock (:meth:`tick`); the newest command
    that answers a state the plant sent is held (zero-order hold); without one for ``command_timeout``
    the brake holds the arm while time goes on."""

    mode = "realtime"

    def __init__(self, plant: Plant, duration: float = 0.0, command_timeout: float = 0.05,
                 safe: SafeRange | None = None, source_timeout: float = 0.2, on_event: Event | None = None,
                 clock: Callable[[], float] = time.perf_counter, policy: str = "slip"):
        if policy not in POLICIES:
            raise ValueError(f"realtime policy must be one of {', '.join(POLICIES)}, got {policy!r}")
        super().__init__(plant, duration, command_timeout, safe, source_timeout, on_event, clock)
        self.policy = policy
        self.slipped_periods = 0
        self.rt_origin: tuple[float, int] | None = None
        self.sent_wall: dict[int, float] = {}
        self.latencies: deque[float] = deque(maxlen=20000)
        self._stats, self._stats_at = {}, -1e9

    @property
    def resume_delay(self) -> float:
        """A fresh command after ``command_timeout`` (the brake holds the arm meanwhile)."""
        return self.command_timeout

    def _take(self, cmd: Command, now: float) -> bool:
        stamp = cmd.stamp_ns
        if stamp is None:   # ros2_control: no stamp, the command answers the newest state sent
            stamp = next(reversed(self.sent_wall), None) if self.sent_wall else None
            if stamp is None:
                return False
            if stamp <= self.answered_ns:   # a second command for that state: the newest wins, as in ros2_control
                self.tau, self.last_command_wall = cmd.tau, now
                self.counts["unstamped_repeat"] += 1
                return False
        sent = self.sent_wall.get(stamp)
        if stamp <= self.answered_ns or sent is None:
            self._stamp_rejected(stamp, self.plant.time_ns)
            return False
        self.latencies.append(now - sent)
        if now - sent < ns_to_seconds(self.plant.period_ns):
            self.counts["answered_in_period"] += 1
        self.tau, self.answered_ns, self.last_command_wall = cmd.tau, stamp, now
        if self.phase is Phase.WAITING:
            self.rt_origin, self.wall_start = (now, self.plant.k), now
            self._release()
        return False

    def note_sent(self, stamp_ns: int) -> None:
        """The state stamped ``stamp_ns`` went out now (for latency and stale-stamp checks)."""
        self.sent_wall[stamp_ns] = self.clock()
        if len(self.sent_wall) > SENT_KEEP:
            self.sent_wall.pop(next(iter(self.sent_wall)))

    def next_deadline(self) -> float | None:
        """Wall time at which the next period falls due (None before the start)."""
        if self.rt_origin is None:
            return None
        origin_wall, origin_k = self.rt_origin
        return origin_wall + (self.plant.k - origin_k + 1) * ns_to_seconds(self.plant.period_ns)

    def tick(self) -> int:
        """Step the periods due by now; late ones count as deadline misses.

        ``catch_up`` policy: integrate every due period at once under the held command, as a
        physical arm would move on while nobody commands it. ``slip`` (default): after a stall of
        the plant itself (its process was not scheduled), step one period and let sim time slip
        behind the wall clock by the rest, as a simulator whose real-time factor drops below 1;
        the controller then answers every period, instead of the arm running open-loop through
        tens of milliseconds that the simulation, not the controller, lost.
        """
        if self.rt_origin is None or self.phase is Phase.DONE:
            return 0
        now = self.clock()
        period = ns_to_seconds(self.plant.period_ns)
        origin_wall, origin_k = self.rt_origin
        due = origin_k + int((now - origin_wall) / period) - self.plant.k
        if due <= 0:
            return 0
        self.counts["deadline_misses"] += due - 1
        if self.policy == "slip" and due > 1:
            self.slipped_periods += due - 1
            self.rt_origin = (now - period, self.plant.k)   # the next period falls due one period from now
            # the command timeout counts the plant's running time only: the stall was the plant's own
            self.last_command_wall += (due - 1) * period
            due = 1
        for _ in range(due):
            if self.contested_by:
                self.hold(self.contest_reason)
                self.plant.hold()
            elif now - self.last_command_wall > self.command_timeout:
                self.hold(f"no command for over {self.command_timeout * 1e3:.0f} ms")
                self.plant.hold()
            else:
                self._advance()
            if self._check_done(now):
                break
        return due

    def summary(self) -> dict:
        """:meth:`PlantRun.summary` with the wall clock's: policy, slipped and late periods, real-time factor,
        the command latency's percentiles."""
        out = super().summary()
        steps = self.plant.k
        wall_periods = steps + self.slipped_periods
        out.update(policy=self.policy, slipped_periods=self.slipped_periods,
                   late_fraction=self.counts["deadline_misses"] / wall_periods if wall_periods else None,
                   real_time_factor=steps / wall_periods if wall_periods else None)
        out.update(self._latency_stats(fresh=self.phase is Phase.DONE))
        return out

    def _latency_stats(self, fresh: bool = False) -> dict:
        """Percentiles of the command latency; recomputed at most once a wall second (the status
        asks at 10 Hz from inside the 1 kHz loop, and 20,000 samples cost a millisecond)."""
        now = self.clock()
        if self.latencies and (fresh or now - self._stats_at >= 1.0):
            lat = np.array(self.latencies) * 1e3
            self._stats = {"latency_p50_ms": float(np.percentile(lat, 50)),
                           "latency_p99_ms": float(np.percentile(lat, 99)),
                           "latency_max_ms": float(lat.max()), "latency_samples": int(lat.size)}
            self._stats_at = now
        return self._stats


#: The drivers by ``mode`` (the plant node's parameter).
RUNS: dict[str, type[PlantRun]] = {"lockstep": LockstepRun, "realtime": RealtimeRun}
MODES = tuple(RUNS)


def plant_run(plant: Plant, mode: str, duration: float = 0.0, policy: str = "slip", **kw) -> PlantRun:
    """The run of ``plant`` under the driver of ``mode`` (``policy``: the realtime driver's)."""
    if mode not in RUNS:
        raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    if mode == "realtime":
        return RealtimeRun(plant, duration, policy=policy, **kw)
    return LockstepRun(plant, duration, **kw)



class LockstepGate:
    """When a lockstep plant may publish its next state, besides the controller's answer.

    - **The recorder** (``wait_for_recorder``): a recorder on the graph acknowledges, on
      ``/recorder/progress``, the newest state it has written; the plant publishes state k only
      while k <= acknowledged + ``lead``. No writer then holds more than ``lead`` periods that the
      recorder has not taken, so no queue overflows whatever the load: the bag is complete by
      construction. The gate waits from the first acknowledgement (or from the start, when a
      recorder is on the graph then) until the recorder leaves the graph.
    - **The pace** (``max_real_time_factor``, like Gazebo's real-time factor): state k is not
      published before ``k Ts / factor`` wall seconds from the start; 0 = as fast as possible.

    Neither changes a number of the run: they only decide when the next state goes out.
    """

    def __init__(self, wait_for_recorder: bool, lead: int, max_real_time_factor: float, period: float):
        self.enabled, self.lead, self.period = bool(wait_for_recorder), int(lead), float(period)
        self.factor = float(max_real_time_factor)
        self.waits_for_recorder = False
        self.acked_k = -1
        self.wall0: float | None = None
        self.k0 = 0
        self.counts = {"recorder_waits": 0, "pace_waits": 0}
        self._held_for: str | None = None
        self.deferred = False   # a stepped state not yet published (the recorder behind, or the pace)
        self.final_wait: float | None = None

    def start(self, wall: float, recorder_present: bool) -> None:
        """The run's first state goes out at ``wall``; with a recorder on the graph, wait for it."""
        self.wall0 = wall
        self.waits_for_recorder = self.enabled and (recorder_present or self.waits_for_recorder)

    def acknowledged(self, stamp_ns: int) -> None:
        """The recorder has every state up to ``stamp_ns`` (a recorder exists: wait for it from now)."""
        self.acked_k = max(self.acked_k, int(round(stamp_ns / seconds_to_ns(self.period))))
        self.waits_for_recorder = self.enabled or self.waits_for_recorder

    def recorder_gone(self) -> None:
        """The recorder left the graph: the loop no longer waits for its acknowledgements."""
        self.waits_for_recorder = False

    def set_pace(self, factor: float, k: int, wall: float) -> None:
        """A new real-time factor from state ``k`` on (no burst to make up for the old pace)."""
        self.factor, self.k0, self.wall0 = float(factor), k, wall

    def holds(self, k: int, wall: float) -> bool:
        """True while state ``k`` must wait (counted once per wait and reason)."""
        reason = None
        if self.waits_for_recorder and k > self.acked_k + self.lead:
            reason = "recorder_waits"
        elif self.wait_s(k, wall) > 0:
            reason = "pace_waits"
        if reason is not None and self._held_for != f"{reason}{k}":
            self._held_for = f"{reason}{k}"
            self.counts[reason] += 1
        return reason is not None

    def defers(self, k: int, wall: float) -> bool:
        """After the step to state ``k``: True (the state deferred, for :meth:`release`) while it must wait."""
        if self.holds(k, wall):
            self.deferred = True
        return self.deferred

    def release(self, k: int, wall: float) -> bool:
        """True once the deferred state ``k`` may go out (it is deferred no more)."""
        if self.deferred and not self.holds(k, wall):
            self.deferred = False
            return True
        return False

    def has_last(self, k: int, wall: float, patience: float = 10.0) -> bool:
        """The run is over at state ``k``: does a recorder waited for have it (or has it been waited for
        ``patience`` wall seconds)?"""
        if not self.waits_for_recorder or self.acked_k >= k:
            return True
        if self.final_wait is None:
            self.final_wait = wall + patience
        return wall > self.final_wait

    def wait_s(self, k: int, wall: float) -> float:
        """Wall seconds until the pace lets state ``k`` out (0 when it may go now). A loop that fell
        behind the pace (a slow answer, a wait for the recorder) is re-anchored at this state: it
        goes on at the pace from here instead of bursting to catch up, so that sim time never
        advances faster than ``factor`` times wall time over any stretch."""
        if self.factor <= 0 or self.wall0 is None:
            return 0.0
        step = self.period / self.factor
        due = self.wall0 + (k - self.k0) * step
        if wall - due > step:   # more than a paced period late: no catching up
            self.k0, self.wall0 = k, wall
            return 0.0
        return max(0.0, due - wall)

    def summary(self) -> dict:
        """The gate in the run summary: whether it waits for a recorder, the last acknowledged period, the pace,
        its counters."""
        return {"wait_for_recorder": self.waits_for_recorder, "recorder_acknowledged_k": self.acked_k,
                "max_real_time_factor": self.factor, **self.counts}

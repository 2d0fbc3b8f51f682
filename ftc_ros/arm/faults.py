"""Actuator faults, paper Eq. 2 and the Section 4.2 scenario Eq. 55.

    tau_t = (I - rho(t)) tau + f(t)    for t >= t_f                      (Eq. 2)

rho(t) is the loss of effectiveness, f(t) the bias. Both are described by data (a form name
and numbers, :class:`Signal`), never by evaluated strings. rho >= 1 (lock-in-place, which the
paper excludes, Section 2.2) is refused. Following errata.md, the lower bound 0 <= rho is not
enforced: Eq. 55's rho_2 = 0.5 sin(pi t) is negative half of the time.

A *locked joint* (:class:`JointLock`, ``fault.kind: locked``; not in the paper) is the other kind: a
brake that holds the joint at its position from the onset. It is not rho = 1 (by Eq. 2 a joint
with no torque, which moves freely under gravity and may stay refused): the joint's velocity is
zero from the first control period that starts at or after the onset, the arm moves on with the
other joints, and the motor's torque on the locked joint goes into the brake
(:meth:`ftc_ros.arm.plant.Plant.advance`).

A *free-swinging joint* (``fault.kind: free``; not in the paper: a broken transmission or a motor
whose drive cut out) delivers no torque at all from the onset: Eq. 2 with rho = 1 and f = 0, which
Eq. 2's own faults may not reach (above), as a kind of its own. Its joint moves under gravity,
friction and the other joints' coupling.

An *intermittent* fault (``fault.intermittent.period`` P > 0, ``duty`` d; not in the paper: a loose
connector) acts only in the windows onset + k P <= t < onset + (k + d) P and delivers the command
between them; P = 0 (the default) is Eq. 55's permanent fault.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

SIGNAL_FORMS = ("constant", "sine", "ramp")
#: fault.kind: Eq. 2's actuator fault, a free-swinging joint (no torque at all), or a brake holding the joint.
FAULT_KINDS = ("actuator", "free", "locked")
TIME_ORIGINS = ("absolute", "onset")


class FaultError(ValueError):
    """A fault description that cannot be simulated, with the reason."""


@dataclass(frozen=True)
class Signal:
    """A scalar time function given by data.

    ``constant``: value(t) = offset.
    ``sine``:     value(t) = offset + amplitude sin(omega (t - t0) + phase),
    ``ramp``:     value(t) = offset + amplitude min(1, max(0, (t - t0) / ramp_time))   (not in the paper:
                  a fault that grows, e.g. a loss of effectiveness reaching 90 % over a few seconds),
    with t0 = 0 (``time_origin='absolute'``) or t0 = the fault onset (``'onset'``).
    """

    form: str = "constant"
    offset: float = 0.0
    amplitude: float = 0.0
    omega: float = 0.0
    phase: float = 0.0
    time_origin: str = "absolute"
    ramp_time: float = 1.0

    def __post_init__(self):
        if self.form not in SIGNAL_FORMS:
            raise FaultError(f"unknown signal form {self.form!r}; valid forms: {', '.join(SIGNAL_FORMS)}")
        if self.time_origin not in TIME_ORIGINS:
            raise FaultError(f"unknown time_origin {self.time_origin!r}; valid: {', '.join(TIME_ORIGINS)}")
        for name in ("offset", "amplitude", "omega", "phase"):
            if not math.isfinite(getattr(self, name)):
                raise FaultError(f"signal {name} must be finite, got {getattr(self, name)}")
        if not (math.isfinite(self.ramp_time) and self.ramp_time > 0):
            raise FaultError(f"signal ramp_time must be > 0 s, got {self.ramp_time}")

    def __call__(self, t: float, onset: float = 0.0) -> float:
        if self.form == "constant":
            return self.offset
        t0 = onset if self.time_origin == "onset" else 0.0
        if self.form == "ramp":
            return self.offset + self.amplitude * min(max((t - t0) / self.ramp_time, 0.0), 1.0)
        return self.offset + self.amplitude * math.sin(self.omega * (t - t0) + self.phase)

    def values(self, t: np.ndarray, onset: float = 0.0) -> np.ndarray:
        """The signal at many times at once, shape of ``t``."""
        if self.form == "constant":
            return np.full(np.shape(t), self.offset)
        t0 = onset if self.time_origin == "onset" else 0.0
        if self.form == "ramp":
            return self.offset + self.amplitude * np.minimum(np.maximum((t - t0) / self.ramp_time, 0.0), 1.0)
        return self.offset + self.amplitude * np.sin(self.omega * (t - t0) + self.phase)

    def upper_bound(self) -> float:
        """sup over t of the signal."""
        if self.form == "ramp":
            return self.offset + max(self.amplitude, 0.0)
        return self.offset + (abs(self.amplitude) if self.form == "sine" else 0.0)


@dataclass(frozen=True)
class ActuatorFault:
    """Eq. 2 on one joint: loss of effectiveness ``rho`` and bias ``bias`` from ``onset`` on."""

    joint: int
    onset: float
    rho: Signal = field(default_factory=Signal)
    bias: Signal = field(default_factory=Signal)
    period: float = 0.0   # intermittent: the windows' period (0: permanent, Eq. 55)
    duty: float = 1.0     # intermittent: the share of each period the fault acts, in (0, 1]
    free: bool = False    # a free-swinging joint: no torque (rho = 1, f = 0), ``free_joint``

    def __post_init__(self):
        if not math.isfinite(self.onset):
            raise FaultError(f"fault onset must be finite, got {self.onset}")
        if not (math.isfinite(self.period) and self.period >= 0 and 0 < self.duty <= 1):
            raise FaultError(f"intermittent windows need period >= 0 and duty in (0, 1], got {self.period}, "
                             f"{self.duty}")
        if self.free:
            if self.rho != Signal("constant", 1.0) or self.bias != Signal():
                raise FaultError("a free joint delivers no torque: rho = 1 and no bias (free_joint)")
        elif self.rho.upper_bound() >= 1.0:
            raise FaultError(
                f"loss of effectiveness rho reaches {self.rho.upper_bound():g} >= 1: that is a "
                "lock-in-place fault, which the paper excludes (Section 2.2: no redundant actuator); "
                "keep offset + |amplitude| < 1"
            )

    def active(self, t: float) -> bool:
        """Whether the fault acts at time t (t >= onset, Eq. 55; inside a window when intermittent)."""
        return t >= self.onset and (self.period == 0 or (t - self.onset) % self.period < self.duty * self.period)

    def acting(self, times: np.ndarray) -> np.ndarray:
        """:meth:`active` at each of ``times``."""
        on = times >= self.onset
        if self.period > 0:
            on &= np.mod(times - self.onset, self.period) < self.duty * self.period
        return on

    def apply(self, t: float, tau: np.ndarray, out: np.ndarray) -> None:
        """Write tau_t of Eq. 2 into ``out`` (which already holds ``tau``) for this joint."""
        if self.active(t):
            j = self.joint
            out[j] = (1.0 - self.rho(t, self.onset)) * tau[j] + self.bias(t, self.onset)


@dataclass(frozen=True)
class JointLock:
    """A brake holding joint ``joint`` (0-based) at its position from ``onset`` (s) on."""

    joint: int
    onset: float

    def __post_init__(self):
        if not math.isfinite(self.onset):
            raise FaultError(f"lock onset must be finite, got {self.onset}")

    def active(self, t: float) -> bool:
        """Whether the brake holds at time t."""
        return t >= self.onset


class FaultSet:
    """Faults on several joints (at most one per joint): actuator faults (delivered torque tau_t of
    Eq. 2) and locked joints (:class:`JointLock`)."""

    def __init__(self, faults: list[ActuatorFault] | tuple = (), n: int | None = None,
                 locks: list[JointLock] | tuple = ()):
        joints = [f.joint for f in faults] + [lock.joint for lock in locks]
        if len(set(joints)) != len(joints):
            raise FaultError(f"at most one fault per joint, got joints {joints}")
        if n is not None:
            bad = [j for j in joints if not 0 <= j < n]
            if bad:
                raise FaultError(f"fault joint index {bad} outside 0..{n - 1}")
        self.faults = tuple(faults)
        self.locks = tuple(locks)

    def locked_at(self, t: float) -> list[int]:
        """The joints the brakes hold at time t (0-based, ascending)."""
        return sorted(lock.joint for lock in self.locks if lock.active(t))

    def delivered_table(self, times: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """tau_t at each of ``times`` (shape (m,), ascending) for a held command ``tau``: shape (m, n)."""
        out = np.empty((times.size, tau.size))
        out[:] = tau
        for f in self.faults:
            if times[-1] < f.onset:   # times ascend: the fault is not on yet
                continue
            j = f.joint
            if times[0] >= f.onset and f.period == 0:
                out[:, j] = (1.0 - f.rho.values(times, f.onset)) * tau[j] + f.bias.values(times, f.onset)
            else:
                on = f.acting(times)
                out[on, j] = (1.0 - f.rho.values(times[on], f.onset)) * tau[j] + f.bias.values(times[on], f.onset)
        return out

    def delivered(self, t: float, tau: np.ndarray) -> np.ndarray:
        """tau_t(t) for the commanded torque ``tau``, shape (n,)."""
        if not self.faults:
            return tau
        out = tau.copy()
        for fault in self.faults:
            fault.apply(t, tau, out)
        return out

    def status(self, t: float) -> list[dict]:
        """Per fault: joint, whether active, current rho and bias (for /fault_status)."""
        rows = []
        for f in self.faults:
            on = f.active(t)
            rows.append({
                "joint": f.joint, "active": on, "onset": f.onset,
                "rho": f.rho(t, f.onset) if on else 0.0, "bias": f.bias(t, f.onset) if on else 0.0,
                **({"kind": "free"} if f.free else {}), **({"period": f.period, "duty": f.duty} if f.period else {}),
            })
        for lock in self.locks:
            rows.append({"joint": lock.joint, "active": lock.active(t), "onset": lock.onset, "kind": "locked"})
        return rows

    def onsets(self) -> list[float]:
        """Every fault's onset, actuator faults and locks alike."""
        return [f.onset for f in self.faults] + [lock.onset for lock in self.locks]

    def __bool__(self) -> bool:
        return bool(self.faults or self.locks)


def free_joint(joint: int, onset: float, period: float = 0.0, duty: float = 1.0) -> ActuatorFault:
    """A free-swinging joint from ``onset``: Eq. 2 with rho = 1, f = 0 (delivered torque exactly 0)."""
    return ActuatorFault(joint, onset, Signal("constant", 1.0), Signal(), period, duty, free=True)


def paper_fault(joint: int = 1, onset: float = 5.0) -> ActuatorFault:
    """Eq. 55: rho_2(t) = 0.5 sin(pi t), f_2(t) = 80 sin(pi (t - 5) / 2), from t = 5 s on joint 2.

    ``joint`` is 0-based (joint 2 of the paper is index 1).
    """
    return ActuatorFault(
        joint=joint,
        onset=onset,
        rho=Signal("sine", amplitude=0.5, omega=math.pi, time_origin="absolute"),
        bias=Signal("sine", amplitude=80.0, omega=math.pi / 2.0, time_origin="onset"),
    )


def joint_index(joint: Any, joint_names: list[str]) -> int:
    """A joint given by URDF name (``joint2``) or 1-based number -> 0-based index."""
    if isinstance(joint, str) and joint in joint_names:
        return joint_names.index(joint)
    if isinstance(joint, (int, np.integer)) and not isinstance(joint, bool) and 1 <= joint <= len(joint_names):
        return int(joint) - 1
    raise FaultError(f"unknown fault joint {joint!r}; valid: {', '.join(joint_names)} (or 1..{len(joint_names)})")


class BatchFaults:
    """The actuator faults of B runs (one :class:`FaultSet` each) evaluated together: Eq. 2 at the RK4
    stage times for every run in one array expression, with the arithmetic of
    :meth:`FaultSet.delivered_table` (so each run's table has its bits)."""

    def __init__(self, sets: list[FaultSet]):
        entries = [(r, f) for r, fs in enumerate(sets) for f in fs.faults]
        self.rows = np.array([r for r, _ in entries], int)
        self.joints = np.array([f.joint for _, f in entries], int)
        self.onset = np.array([f.onset for _, f in entries], float)
        self.period = np.array([f.period for _, f in entries], float)
        self.duty = np.array([f.duty for _, f in entries], float)
        self.intermittent = bool(np.any(self.period > 0))
        self.rho = _SignalArrays([f.rho for _, f in entries], self.onset)
        self.bias = _SignalArrays([f.bias for _, f in entries], self.onset)

    def tables(self, times: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """tau_t at ``times`` (m,) for the held commands ``tau`` (B, n): shape (B, m, n)."""
        out = np.repeat(tau[:, None, :], times.size, axis=1)
        if self.rows.size == 0:
            return out
        live = times[-1] >= self.onset   # faults already on at some stage of this period
        if not live.any():
            return out
        rows, joints, onset = self.rows[live], self.joints[live], self.onset[live]
        commanded = tau[rows, joints][:, None]
        value = (1.0 - self.rho.values(times, live)) * commanded + self.bias.values(times, live)
        on = times[None, :] >= onset[:, None]
        if self.intermittent:
            period, duty = self.period[live, None], self.duty[live, None]
            since = np.mod(times[None, :] - onset[:, None], np.where(period > 0, period, 1.0))
            on &= (period == 0) | (since < duty * period)
        out[rows, :, joints] = np.where(on, value, commanded)
        return out


class _SignalArrays:
    """Many :class:`Signal` values side by side (one per fault), evaluated as ``Signal.values`` does."""

    def __init__(self, signals: list[Signal], onset: np.ndarray):
        self.constant = np.array([s.form == "constant" for s in signals], bool)
        self.ramp = np.array([s.form == "ramp" for s in signals], bool)
        self.ramp_time = np.array([s.ramp_time for s in signals], float)
        self.offset = np.array([s.offset for s in signals], float)
        self.amplitude = np.array([s.amplitude for s in signals], float)
        self.omega = np.array([s.omega for s in signals], float)
        self.phase = np.array([s.phase for s in signals], float)
        self.t0 = np.where([s.time_origin == "onset" for s in signals], onset, 0.0)

    def values(self, times: np.ndarray, which: np.ndarray) -> np.ndarray:
        """Each selected signal at ``times``: shape (selected, m)."""
        c = (self.offset[which, None], self.amplitude[which, None], self.omega[which, None], self.phase[which, None])
        since = times[None, :] - self.t0[which, None]
        sine = c[0] + c[1] * np.sin(c[2] * since + c[3])
        if self.ramp[which].any():
            ramp = c[0] + c[1] * np.minimum(np.maximum(since / self.ramp_time[which, None], 0.0), 1.0)
            sine = np.where(self.ramp[which, None], ramp, sine)
        return np.where(self.constant[which, None], c[0], sine)

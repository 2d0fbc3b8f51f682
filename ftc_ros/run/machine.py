"""What this machine allows a realtime loop, measured at start: the ceiling a 1 kHz loop runs under.

Two figures, each a few hundred milliseconds to take:

- *a busy thread's lost periods* (:func:`machine_availability`): a thread that never sleeps and
  reads the clock in a tight loop still misses whole periods when the OS (or, on a virtual machine,
  the host) deschedules it; that fraction bounds the share of periods any loop here makes on time;
- *a DDS hop* (``ftc_ros.nodes.dds_probe.dds_hop_ms``, needs rclpy): one message between two DDS
  participants of this process. A round trip through a controller is two hops plus its step, and
  between processes the hops cost more than here, so a hop bounds the round trip from below.

:class:`MachineCeiling` turns them into one line: whether the requested control period is
feasible, with the figures. The rule (stated, not tuned): *feasible* when at most 1 % of periods
are lost and two hops take at most a quarter of the period at the median and the whole period at
p99; *marginal* when at most 5 % are lost and two median hops fit in half the period; else *not
feasible*. ``ftc-ros bench ros`` measures the bare round trip between two processes itself and
judges it by the same rule (with the round trip for the two hops).
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

#: The rule's bounds: the share of periods a busy thread may lose, and the round trip's median as a
#: share of the period, for *feasible* and for *marginal* (its p99 within the period for *feasible*).
FEASIBLE_LOST, MARGINAL_LOST = 0.01, 0.05
FEASIBLE_TRIP, MARGINAL_TRIP = 0.25, 0.5


def machine_availability(seconds: float = 5.0, period: float = 1e-3) -> dict:
    """How often this machine lets a busy thread run: the gaps a tight loop sees between clock reads.

    On a virtual machine whose virtual CPUs the host deschedules, a thread that never sleeps still
    misses whole periods; that fraction bounds what any 1 kHz loop here can achieve.
    """
    end = time.perf_counter() + seconds
    last, gaps = time.perf_counter(), []
    while True:
        now = time.perf_counter()
        if now - last > period / 2:
            gaps.append(now - last)
        last = now
        if now > end:
            break
    lost = sum(int(g / period) for g in gaps if g > period)
    return {"seconds": seconds, "late_fraction": lost / (seconds / period), "max_gap_ms": max(gaps, default=0) * 1e3,
            "gaps_over_5ms": sum(g > 5e-3 for g in gaps)}


@dataclass(frozen=True)
class MachineCeiling:
    """The measured ceiling of a realtime loop at ``period`` (s). ``round_trip_*_ms``: two DDS hops
    (the plant at start) or a bare round trip between processes (``ftc-ros bench ros``); None when
    it could not be measured."""

    period: float
    lost_fraction: float
    max_gap_ms: float
    round_trip_p50_ms: float | None
    round_trip_p99_ms: float | None
    round_trip_source: str = "two DDS hops in this process"

    @property
    def on_time_ceiling(self) -> float:
        """The share of periods a loop here can make on time at best (1 - the busy thread's lost share)."""
        return max(0.0, 1.0 - self.lost_fraction)

    def verdict(self) -> str:
        """``feasible``, ``marginal`` or ``not feasible`` (the rule of the module docstring)."""
        if not self.shortfalls():
            return "feasible"
        p50 = 0.0 if self.round_trip_p50_ms is None else self.round_trip_p50_ms   # unknown: not held against it
        if self.lost_fraction <= MARGINAL_LOST and p50 <= MARGINAL_TRIP * self.period * 1e3:
            return "marginal"
        return "not feasible"

    def shortfalls(self) -> list[str]:
        """Which conditions of *feasible* the figures miss, in words (empty: feasible; a figure not
        measured is not held against it)."""
        period_ms, out = self.period * 1e3, []
        if self.lost_fraction > FEASIBLE_LOST:
            out.append(f"a busy thread loses {self.lost_fraction:.1%} of periods (feasible: at most "
                       f"{FEASIBLE_LOST:.0%}, marginal: {MARGINAL_LOST:.0%})")
        if self.round_trip_p50_ms is not None and self.round_trip_p50_ms > FEASIBLE_TRIP * period_ms:
            out.append(f"the round trip's median {self.round_trip_p50_ms:.3f} ms is more than a quarter of the "
                       f"period (marginal up to half: {MARGINAL_TRIP * period_ms:g} ms)")
        if self.round_trip_p99_ms is not None and self.round_trip_p99_ms > period_ms:
            out.append(f"its p99 {self.round_trip_p99_ms:.3f} ms is more than the period")
        return out

    def line(self) -> str:
        """One line: the verdict for the period, with the measured figures and, unless feasible, why."""
        if self.round_trip_p50_ms is None:
            trip = "round trip not measured"
        elif self.round_trip_p99_ms is None:
            trip = f"{self.round_trip_source} {self.round_trip_p50_ms:.3f} ms"
        else:
            trip = f"{self.round_trip_source} p50 {self.round_trip_p50_ms:.3f} ms, p99 {self.round_trip_p99_ms:.3f} ms"
        why = self.shortfalls()
        return (f"a {self.period * 1e3:g} ms realtime period is {self.verdict()} on this machine: a busy thread "
                f"loses {self.lost_fraction:.1%} of periods (longest gap {self.max_gap_ms:.1f} ms), {trip}; at best "
                f"{self.on_time_ceiling:.1%} of periods on time" + (f" (why not feasible: {'; '.join(why)})"
                                                                    if why else ""))

    def as_dict(self) -> dict:
        """The figures and the verdict, for the run summary and ``bench ros``."""
        return {**asdict(self), "on_time_ceiling": self.on_time_ceiling, "verdict": self.verdict()}


def measure_ceiling(period: float, hop_ms=None, seconds: float = 0.5) -> MachineCeiling:
    """The ceiling at ``period``: the busy thread over ``seconds``, and ``hop_ms()`` -> (p50, p99) of one
    DDS hop in ms, or None (doubled into a round trip)."""
    avail = machine_availability(seconds, period)
    hops = hop_ms() if hop_ms is not None else None
    p50, p99 = (2 * hops[0], 2 * hops[1]) if hops else (None, None)
    return MachineCeiling(period, avail["late_fraction"], avail["max_gap_ms"], p50, p99)


def cpu_busy(seconds: float = 0.2, stat: str = "/proc/stat") -> dict[int, float]:
    """Each CPU's busy share (0..1) over ``seconds``, from the kernel's per-CPU counters (Linux)."""
    def read() -> dict[int, tuple[int, int]]:
        out = {}
        with open(stat) as f:
            for line in f:
                name, *fields = line.split()
                if name.startswith("cpu") and name[3:].isdigit():
                    ticks = [int(v) for v in fields[:8]]
                    out[int(name[3:])] = (ticks[3] + ticks[4], sum(ticks))   # idle + iowait, all
        return out
    before = read()
    time.sleep(seconds)
    after = read()
    return {cpu: 1.0 - (after[cpu][0] - before[cpu][0]) / max(1, after[cpu][1] - before[cpu][1])
            for cpu in before if cpu in after}


def lockstep_cpus(allowed: set[int], busy: dict[int, float]) -> tuple[int, int] | None:
    """Where a pinned lockstep graph goes (``ftc-ros experiment --pin``): its ping-pong (plant,
    controller, trajectory) on the least busy CPU this process may use, the recorder on the next
    least busy; None with fewer than two CPUs to choose from."""
    ranked = sorted(allowed, key=lambda c: (busy.get(c, 0.0), c))
    return (ranked[0], ranked[1]) if len(ranked) >= 2 else None

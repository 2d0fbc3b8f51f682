"""docs/performance-notes.md's table "the step's critical path against 0.6x": lockstep runs with the
timeline on, with and without the recorder, free and pinned, each beside a bare round trip measured
just before it, and the law's warm cost (``ControllerRun.update`` in a tight loop) for comparison.

Usage: python scripts/lockstep_timeline.py [LAW] [SECONDS]   (default ftsmc, 4 s of sim time per run)
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ftc_ros.cli.bench_ros import echo_rate, run_loop
from ftc_ros.cli.graph import DomainLease
from ftc_ros.laws import make_law
from ftc_ros.run.controller_run import ControllerRun
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.timeline import ENV, critical_path, load, step_breakdown
from ftc_ros.wire.messages import Reference

VARIANTS = ((True, False), (False, False), (False, True), (True, True))   # (recorder, pinned)


def warm_law_us(law: str, steps: int = 5000) -> float:
    """us per ``ControllerRun.update`` of ``law`` in a tight loop (warm caches), on a fixed state."""
    sc = Scenario.from_params({"control_law": law})
    run = ControllerRun(sc.model.joint_names, {**sc.params, "control_law": law},
                        lambda name, params: make_law(name, sc.model, params, sc.control_period), detect=False)
    q, qd = np.array([0.1, 0.2, 0.3][:sc.model.n]), np.zeros(sc.model.n)
    rq, rqd, rqdd = sc.trajectory.samples(np.arange(steps) * sc.control_period)
    started = time.perf_counter()
    for k in range(steps):
        run.update(k * 1_000_000, q, qd, Reference(rq[k], rqd[k], rqdd[k]))
    return 1e6 * (time.perf_counter() - started) / steps


def main(argv: list[str]) -> int:
    law = argv[0] if argv else "ftsmc"
    seconds = float(argv[1]) if len(argv) > 1 else 4.0
    print(f"`{law}` warm (ControllerRun.update, tight loop): {warm_law_us(law):.1f} us")
    print("| run | bare round trip [/s] | steps/s | law in the loop | plant's step | plant work | controller work "
          "| two hops |\n| --- | --- | --- | --- | --- | --- | --- | --- |")
    lease = DomainLease.reserve()
    try:
        for record, pin in VARIANTS:
            with tempfile.TemporaryDirectory() as tmp:
                out = Path(tmp)
                rt = echo_rate(lease.domain)
                r = run_loop(lease.domain, out, law, seconds, record=record, pin=pin, extra_env={ENV: str(out / "tl")})
                marks = load(out / "tl_plant.npz"), load(out / "tl_controller.npz")
                rows = {label: median for label, median, _, _ in step_breakdown(*marks)}
                path = critical_path(*marks)
            name = f"{'recorder' if record else 'no recorder'}, {'pinned' if pin else 'free'}"
            print(f"| {name} | {rt:,.0f} | {r['steps_per_s']:,.0f} | {rows['controller: c_checked -> c_law']:.0f} | "
                  f"{rows['plant: p_checked -> p_stepped']:.0f} | {path['plant']:.0f} | {path['controller']:.0f} | "
                  f"{path['hops']:.0f} |", flush=True)
    finally:
        lease.release()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

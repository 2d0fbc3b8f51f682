"""Core benchmark: us per control step of each law, per plant step, and steps/s of the scenario.

All figures come from one run of this function, side by side, so their ratios are comparable
on a shared, noisy machine. ``ftc-ros bench`` prints them as markdown.
"""

from __future__ import annotations

import time

import numpy as np

from ..arm.model import RobotModel
from ..arm.resources import default_urdf, robot_urdf
from ..laws import LAWS, PAPER_LAWS, make_law
from ..native import NativeIntegrator
from .batch import simulate_batch
from .scenario import Scenario
from .simulator import sample_count, simulate


def _per_call_us(fn, repeat: int) -> float:
    """Best of 3 batches of ``repeat`` calls, in us per call."""
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(repeat):
            fn()
        best = min(best, (time.perf_counter() - start) / repeat)
    return best * 1e6


def plant_period_us(repeat: int) -> dict[str, float]:
    """One control period (10 RK4 steps, fault active): the compiled step (Pinocchio's ABA, and engine serial's own)
    and the numpy integrator."""
    sc = Scenario.paper("nn_stsmc")
    out = {}
    tau = np.array([1.0, 20.0, 3.0])
    for backend in ("native", "serial", "numpy"):
        plant = Scenario.paper("nn_stsmc", engine="serial").make_plant() if backend == "serial" else sc.make_plant()
        if backend == "numpy":
            plant.use_numpy_integrator()
        elif plant.backend != backend:
            continue
        plant.k = 6000   # inside the fault window, so the fault is evaluated
        out[backend] = _per_call_us(lambda p=plant: (p.advance(tau), setattr(p, "k", 6000)), repeat)
    return out


def plant_period_parts_us(repeat: int) -> dict[str, float] | None:
    """Where the compiled period goes: the fault table (numpy, Eq. 2 at the 21 stage times), the
    call into C++ without a step, the 40 stage evaluations (ABA + Xi) of 10 RK4 steps, and one
    Pinocchio ABA called from Python (its own cost plus the call). None without the compiled step."""
    import pinocchio as pin
    sc = Scenario.paper("nn_stsmc")
    plant = sc.make_plant()
    if plant.backend != "native":
        return None
    plant.k = 6000
    tau = np.array([1.0, 20.0, 3.0])
    stages = plant.time + plant._stage_offsets
    loads = plant.faults.delivered_table(stages, tau)
    native, args = plant._native, (plant._coulomb, plant._viscous, plant.h)
    call = _per_call_us(lambda: native.advance(plant.q, plant.qd, loads, *args, 0), repeat)
    steps = _per_call_us(lambda: native.advance(plant.q, plant.qd, loads, *args, plant.substeps), repeat)
    model, data = sc.model.model, sc.model.model.createData()
    q, qd = np.array([0.1, 0.2, 0.3]), np.array([0.3, -0.2, 0.1])
    evaluations = 4 * plant.substeps
    aba = min(native.aba_seconds(q, qd, tau, 20 * repeat) or float("nan") for _ in range(3)) * 1e6
    return {"fault table": _per_call_us(lambda: plant.faults.delivered_table(stages, tau), repeat),
            "call into C++, no step": call,
            f"{evaluations} stage evaluations in C++": steps - call,
            "per stage evaluation in C++": (steps - call) / evaluations,
            "Pinocchio's ABA alone in C++, per call": aba,
            f"the floor: {evaluations} x ABA alone": evaluations * aba,
            "pinocchio.aba from Python, per call": _per_call_us(lambda: pin.aba(model, data, q, qd, tau), repeat)}


def batched_rk4_us(repeat: int, rows: int = 32, robots: tuple = (None, "panda")) -> dict[str, float]:
    """The compiled RK4 of one control period alone (``advance_batch``: no fault table, no law), per row
    of a batch of ``rows``, on each engine's stage evaluation, for the Table 1 arm and the Panda."""
    out = {}
    for robot in robots:
        model = RobotModel(robot_urdf(robot) if robot else default_urdf())
        native = NativeIntegrator.create(model.model)
        if native is None:
            return out
        rng = np.random.default_rng(0)
        n = model.n
        x0 = np.ascontiguousarray(rng.normal(0.0, 0.3, (rows, 2 * n)))
        loads = np.ascontiguousarray(rng.normal(0.0, 5.0, (rows, 21, n)))
        coulomb, viscous = np.full((rows, n), 0.2), np.full((rows, n), 0.1)
        for engine in ("pinocchio", "serial"):
            if not native.use_serial(engine == "serial"):
                continue
            args = (x0.copy(), loads, coulomb, viscous, 1e-4, 10)   # the state advances in place, period after period
            out[f"{robot or 'Table 1 arm'}, `{engine}`"] = _per_call_us(
                lambda step=native.advance_batch, a=args: step(*a), repeat) / rows
    return out


def batch_rows(duration: float, size: int = 32, engines: tuple[str, ...] = ("pinocchio", "serial")) -> list[str]:
    """Cost per run of a batch of ``size`` draws (the paper's fault at drawn onsets, as a study's) against
    a single ``simulate`` of the same scenario, per paper law and engine, measured side by side; the
    last column: a single run on the reference engine against a batched run on the last engine."""
    rows = [f"| law ({duration:g} s, 1 ms) | engine | single `simulate`, s | batch of {size}, s per run | "
            "per row-period, us | single / batched | reference single / this batched |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    rng = np.random.default_rng(0)
    onsets = rng.uniform(0.3, 0.7, size) * duration
    periods = sample_count(duration, 1e-3)
    for name in PAPER_LAWS:
        reference = None
        for engine in engines:
            scenarios = [Scenario.paper(name, duration=duration, engine=engine, **{"fault.onset": float(t)})
                         for t in onsets]
            started = time.perf_counter()
            simulate(scenarios[0])
            single = time.perf_counter() - started
            reference = reference or single
            started = time.perf_counter()
            simulate_batch(scenarios)
            per_run = (time.perf_counter() - started) / size
            rows.append(f"| `{name}` | {engine} | {single:.3f} | {per_run:.3f} | {per_run / periods * 1e6:.1f} | "
                        f"{single / per_run:.1f}x | {reference / per_run:.1f}x |")
    return rows


def batch_size_rows(sizes=(1, 4, 8, 16, 32, 64), duration: float = 1.0, law: str = "nn_stsmc",
                    engines: tuple[str, ...] = ("pinocchio", "serial")) -> list[str]:
    """us per row-period of ``simulate_batch`` for each batch size (the first B of max(sizes) draws of the
    fault onset), beside a single ``simulate``, per engine: where a bigger batch stops paying."""
    periods = sample_count(duration, 1e-3)
    rows = [f"| `{law}`, us per row-period ({duration:g} s runs) | single `simulate` | "
            + " | ".join(f"B = {b}" for b in sizes) + " |", "| --- " * (len(sizes) + 2) + "|"]
    for engine in engines:
        scenarios = [Scenario.paper(law, duration=duration, engine=engine,
                                    **{"fault.onset": 0.3 * duration + 0.005 * i}) for i in range(max(sizes))]
        started = time.perf_counter()
        try:
            simulate(scenarios[0])
        except ValueError:   # engine serial without the compiled step
            continue
        cells = [f"{(time.perf_counter() - started) / periods * 1e6:.1f}"]
        for size in sizes:
            started = time.perf_counter()
            simulate_batch(scenarios[:size])
            cells.append(f"{(time.perf_counter() - started) / size / periods * 1e6:.1f}")
        rows.append(f"| {engine} | {' | '.join(cells)} |")
    return rows


def run_core_bench(duration: float = 20.0, repeat: int = 2000, batch_duration: float = 5.0) -> str:
    """``ftc-ros bench core``: per-step costs of the plant and each law, whole runs, ratios measured side by side."""
    sc = Scenario.paper("nn_stsmc")
    plant = sc.make_plant()
    q, qd = np.array([-0.1, -0.05, -0.02]), np.array([0.05, 0.02, 0.01])
    ref = sc.trajectory(6.0)
    rows = ["| item | us per call |", "| --- | --- |"]
    for backend, us in plant_period_us(repeat // 4).items():
        rows.append(f"| plant period (1 ms = {plant.substeps} RK4 steps), `{backend}` integrator | {us:.1f} |")
    for part, us in (plant_period_parts_us(repeat // 4) or {}).items():
        rows.append(f"| of the compiled period: {part} | {us:.2f} |")
    for which, us in batched_rk4_us(max(1, repeat // 40)).items():
        rows.append(f"| the compiled RK4 alone, per row of a batch of 32: {which} | {us:.1f} |")
    for name in LAWS:
        law = make_law(name, sc.model, sc.params, sc.control_period)
        us = _per_call_us(lambda law=law: law.step(6.0, q, qd, ref), repeat)
        rows.append(f"| control step `{name}` | {us:.1f} |")
    rows += ["", f"| scenario ({duration:g} s, 1 ms) | wall s | control steps / s |", "| --- | --- | --- |"]
    total = 0.0
    for name in PAPER_LAWS:
        res = simulate(Scenario.paper(name, duration=duration))
        total += res.wall_time_s
        rows.append(f"| `{name}` | {res.wall_time_s:.2f} | {res.samples / res.wall_time_s:,.0f} |")
    rows.append(f"| all four, one after another | {total:.2f} | |")
    rows += ["", *batch_rows(batch_duration), "", *batch_size_rows()]
    return "\n".join(rows)

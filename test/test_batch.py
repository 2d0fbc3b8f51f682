"""Batched runs: one law instance stepping B runs at once gives each row the single run's bits."""

import numpy as np
import pytest

from ftc_ros.laws import LAWS, make_law
from ftc_ros.wire.messages import Reference

ALL_LAWS = sorted(LAWS)


def _inputs(arm, rows: int, steps: int, seed: int = 3):
    """States and references for ``rows`` runs over ``steps`` samples: smooth, different per row."""
    rng = np.random.default_rng(seed)
    n = arm.n
    t = np.arange(steps) * 1e-3
    phase = rng.uniform(0, 2 * np.pi, (rows, 1, n))
    q = 0.3 * np.sin(3 * t[None, :, None] + phase) + rng.normal(0, 1e-3, (rows, steps, n))
    qd = 0.9 * np.cos(3 * t[None, :, None] + phase) + rng.normal(0, 1e-2, (rows, steps, n))
    ref = 0.3 * np.sin(3 * t[None, :, None] + phase + 0.01)
    return t, q, qd, ref


@pytest.mark.parametrize("name", ALL_LAWS)
def test_batched_law_rows_equal_single_runs_bit_for_bit(arm, name):
    rows, steps = 4, 60
    t, q, qd, ref = _inputs(arm, rows, steps)
    singles = [make_law(name, arm) for _ in range(rows)]
    batch = make_law(name, arm).batched(rows)
    for k in range(steps):
        r = Reference(ref[:, k], 0.9 * np.cos(3 * t[k]) + 0 * ref[:, k], -2.7 * ref[:, k])
        tau_b = batch.step_over(1e-3, t[k], q[:, k], qd[:, k], r)
        assert tau_b.shape == (rows, arm.n)
        sig_b = batch.signals()
        for i, law in enumerate(singles):
            ri = Reference(r.q[i], r.qd[i], r.qdd[i])
            tau = law.step_over(1e-3, t[k], q[i, k], qd[i, k], ri)
            assert np.array_equal(tau, tau_b[i]), (name, k, i, tau - tau_b[i])
            for key, value in law.signals().items():
                assert np.array_equal(value, sig_b[key][i]), (name, key, k, i)


# ----- whole runs: simulate_batch's rows against simulate ------------------------------------------
from ftc_ros.native import backend  # noqa: E402
from ftc_ros.run.batch import batch_problem, simulate_batch  # noqa: E402
from ftc_ros.run.scenario import Scenario  # noqa: E402
from ftc_ros.run.simulator import simulate  # noqa: E402

#: Draws of one configuration, each row something of its own: fault onset, joint and size, encoder
#: noise, a state delay and a lost command, torque limits, friction, a locked joint, q(0), a bias the
#: safety brake holds (a tight velocity range).
ROWS = [
    {"fault.onset": 0.3},
    {"fault.onset": 0.55, "fault.joint": "joint1", "fault.bias.amplitude": 30.0, "initial_positions": [0.002, 0, 0]},
    {"fault.onset": 0.4, "sensor.enabled": True, "sensor.noise_sd": 1e-4, "sensor.velocity_noise_sd": 1e-3,
     "sensor.seed": 7},
    {"fault.onset": 0.35, "link.state_delay_periods": 2, "link.command_drop": 0.05, "link.seed": 3},
    {"fault.onset": 0.5, "actuator.saturate": True, "actuator.effort_limits": [126.0, 47.0, 32.0]},
    {"fault.onset": 0.45, "uncertainty.scale": 3.0},
    {"fault.onset": 0.6, "fault.kind": "locked", "fault.joint": "joint3"},
    {"fault.enabled": False},
    {"fault.onset": 0.3, "fault2.enabled": True, "fault2.joint": "joint3", "fault2.onset": 0.5,
     "fault2.rho.form": "ramp", "fault2.rho.amplitude": 0.9, "fault2.rho.ramp_time": 0.3,
     "fault2.rho.time_origin": "onset"},
    {"fault.onset": 0.3, "fault.bias.amplitude": 2000.0, "safety.velocity_factor": 1.0},
]


def _scenarios(law: str, rows=ROWS, duration: float = 1.0, engine: str | None = None) -> list[Scenario]:
    out = []
    for extra in rows:
        extra = dict(extra) | ({"engine": engine} if engine else {})
        scale = extra.pop("uncertainty.scale", None)
        s = Scenario.paper(law, duration=duration, **extra)
        if scale is not None:
            s = Scenario.paper(law, duration=duration, **extra, **{
                k: [v * scale for v in s.params[k]] for k in ("uncertainty.coulomb", "uncertainty.viscous")})
        out.append(s)
    return out


def _assert_same(batched, single):
    for key in ("t", "q", "qd", "q_ref", "tau_cmd", "tau_delivered"):
        assert np.array_equal(getattr(batched, key), getattr(single, key), equal_nan=True), key
    assert (batched.q_measured is None) == (single.q_measured is None)
    if single.q_measured is not None:
        assert np.array_equal(batched.q_measured, single.q_measured)
    assert batched.signals.keys() == single.signals.keys()
    for key, value in single.signals.items():
        assert np.array_equal(batched.signals[key], value), key
    assert batched.detections == single.detections
    assert repr(batched.metrics()) == repr(single.metrics())   # NaN (a run ended at t = 0) equals itself here
    assert repr(batched.verdict()) == repr(single.verdict())
    for key in ("brake_steps", "saturated_time_s", "peak_demand_nm", "state", "steps", "integrator"):
        assert batched.run.get(key) == single.run.get(key), key


@pytest.mark.parametrize("law", ["ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc"])
@pytest.mark.parametrize("engine", [None, "serial"])
def test_every_row_of_a_batch_is_its_single_run_bit_for_bit(law, engine):
    """Ten draws (full groups of the serial engine's lanes and a remainder padded with copies; from 0.6 s
    a locked row takes its own step; the last row's periods the safety brake undoes, the one brake of both)."""
    if engine == "serial" and backend() != "native":
        pytest.skip("the compiled step is not built")
    scenarios = _scenarios(law, engine=engine)
    assert batch_problem(scenarios) is None
    batch = simulate_batch(scenarios)
    for batched, scenario in zip(batch, scenarios):
        _assert_same(batched, simulate(scenario))
    assert batch[-1].run["brake_steps"] > 0 and all(r.run["brake_steps"] == 0 for r in batch[:-1])


def test_a_row_the_controller_refuses_is_its_single_run_too():
    """A law whose output leaves max_effort on one row: that row is the single run (reset, retried,
    ended), the others are untouched by it."""
    rows = [{"fault.onset": 0.1, "max_effort": 150.0},
            {"fault.onset": 0.1, "max_effort": 150.0, "initial_positions": [1.0, 0.5, 0.0]}]
    scenarios = _scenarios("ftsmc", rows, duration=0.3)
    results = simulate_batch(scenarios)
    singles = [simulate(s) for s in scenarios]
    assert [r.run["controller_refused"] > 0 for r in singles] == [False, True]
    for batched, single in zip(results, singles):
        _assert_same(batched, single)
        assert batched.run["controller_refused"] == single.run["controller_refused"]


def test_what_a_batch_cannot_hold_is_said():
    a, b = _scenarios("ftsmc", ROWS[:1]) + _scenarios("nn_stsmc", ROWS[:1])
    assert "different law" in batch_problem([a, b])
    c = Scenario.paper("ftsmc", duration=1.0, **{"ftsmc.k1": [1.0, 2.0, 3.0]})
    assert "gains" in batch_problem([a, c])
    d = Scenario.paper("ftsmc", duration=2.0)
    assert "duration" in batch_problem([a, d])
    with pytest.raises(ValueError, match="cannot run as one batch"):
        simulate_batch([a, b])


def test_a_payload_the_laws_do_not_know_batches_and_changes_the_arm():
    """payload_scale moves the plant's arm, not the controller's model; rows of one payload batch."""
    rows = [{"fault.onset": 0.3, "payload_scale": 1.5}, {"fault.onset": 0.45, "payload_scale": 1.5}]
    scenarios = _scenarios("pftc_stsmc", rows, duration=0.8)
    assert batch_problem(scenarios) is None
    assert "payload" in batch_problem([*scenarios, *_scenarios("pftc_stsmc", ROWS[:1], duration=0.8)])
    for batched, scenario in zip(simulate_batch(scenarios), scenarios):
        _assert_same(batched, simulate(scenario))
    nominal = simulate(_scenarios("pftc_stsmc", [{"fault.onset": 0.3}], duration=0.8)[0])
    assert not np.array_equal(nominal.q, simulate(scenarios[0]).q)
    assert scenarios[0].make_plant().model.model.inertias[3].mass == pytest.approx(1.5 * 23.1)
    assert scenarios[0].model.model.inertias[3].mass == pytest.approx(23.1)


def test_groups_keep_equal_keys_together_in_near_equal_parts():
    from ftc_ros.run.batch import groups
    keys = ["a"] * 50 + [None, "b", "a"]
    out = groups(keys, size=32)
    assert sorted(i for g in out for i in g) == list(range(len(keys)))
    sizes = sorted(len(g) for g in out if keys[g[0]] == "a")
    assert sizes == [25, 26]                         # 51 runs of "a": two parts, not 32 + 19
    assert [50] in out and [51] in out               # the run alone (None) and the only "b"
    assert all(len({keys[i] for i in g}) == 1 for g in out)


def _perfdoc():
    """scripts/perfdoc.py (developer tooling, not in the package)."""
    import importlib.util
    from pathlib import Path
    spec = importlib.util.spec_from_file_location("perfdoc", Path(__file__).resolve().parents[1] / "scripts/perfdoc.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.comparison, module.table_values, module.in_machine_units


def test_the_performance_page_compares_rows_both_versions_print():
    comparison, table_values, in_machine_units = _perfdoc()
    old = "| item | us per call |\n| --- | --- |\n| plant period | 43.1 |\n| control step `ftsmc` | 15.0 |\n"
    new = old.replace("43.1", "21.55") + "| a new row | 3.0 |\n| `nn_stsmc` | 0.543 | 0.187 | 37.4 | 2.9x |\n"
    assert table_values(new) == {"plant period": 21.55, "control step `ftsmc`": 15.0, "a new row": 3.0,
                                 "`nn_stsmc`": 0.543}
    rows = comparison(old, new, "abc", "def")
    assert rows[2] == "| plant period | 43.10 | 21.55 | 0.50 |" and len(rows) == 4
    scaled = in_machine_units(old, numpy_op_ns=431.0).splitlines()
    assert scaled[0].endswith("in `np.add` of this run |") and scaled[2] == "| plant period | 43.1 | 100 |"


def test_a_law_that_does_not_declare_batchable_runs_alone():
    """Every built-in law declares it; a subclass (a plugin overriding step) does not inherit it."""
    from ftc_ros.laws.base import is_batchable
    from ftc_ros.laws.ftsmc import Ftsmc
    from ftc_ros.run.batch import batch_key
    assert all(is_batchable(LAWS[name]) for name in ALL_LAWS if LAWS[name].__module__.startswith("ftc_ros."))

    class Mine(Ftsmc):
        name = "mine"
    assert not is_batchable(Mine)
    scenario = _scenarios("ftsmc", ROWS[:1])[0]
    assert batch_key(scenario) is not None
    LAWS["mine"] = Mine
    try:
        scenario = Scenario.from_params({**scenario.params, "control_law": "mine"}, scenario.model)
        assert batch_key(scenario) is None and "batchable" in batch_problem([scenario, scenario])
    finally:
        del LAWS["mine"]

"""The controller's run in the core (ControllerRun): one implementation of what the controller decides,
driven by simulate and by controller_node alike."""

from __future__ import annotations

import numpy as np

from ftc_ros.laws import make_law
from ftc_ros.run.controller_run import ControllerRun
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.messages import Reference


def make_run(flat_extra=None):
    sc = Scenario.paper("nn_stsmc", duration=0.05)
    flat = {**sc.params, **(flat_extra or {})}

    def build(name, params):
        return make_law(name, sc.model, params, sc.control_period)
    return sc, ControllerRun(sc.model.joint_names, flat, build)


def state_and_ref(sc, k=0):
    q, qd, qdd = sc.trajectory.samples(np.array([k * sc.control_period]))
    return sc.q0.copy(), np.zeros(sc.model.n), Reference(q[0], qd[0], qdd[0])


def test_a_state_answered_once_gets_the_same_answer_without_a_second_step():
    sc, run = make_run()
    q, qd, ref = state_and_ref(sc)
    first = run.update(0, q, qd, ref)
    assert first.tau is not None and not first.repeated and run.steps == 1
    again = run.update(0, q + 1.0, qd, ref)   # a re-send (whatever its values): the same command
    assert again.repeated and np.array_equal(again.tau, first.tau) and run.steps == 1


def test_without_a_reference_the_run_waits():
    sc, run = make_run()
    q, qd, _ = state_and_ref(sc)
    out = run.update(5_000_000, q, qd)   # the book is empty
    assert out.tau is None and "no /reference sample for t=0.005000 s" in out.waiting and run.steps == 0


def test_the_max_effort_guard_refuses_and_resets_the_law():
    sc, run = make_run({"max_effort": 1e-9})
    q, qd, ref = state_and_ref(sc)
    out = run.update(0, q + 0.01, qd, ref)
    assert out.tau is None and "beyond max_effort = 1e-09 Nm" in out.refused and run.refused_outputs == 1
    assert run.answered is None and run.steps == 0


def test_a_change_switches_or_updates_gains_keeping_state():
    sc, run = make_run()
    q, qd, ref = state_and_ref(sc)
    run.update(0, q, qd, ref)
    law = run.law
    assert run.change({**run.flat, "nn_stsmc.eta": 0.02}, {"nn_stsmc.eta"}) == "gains"
    assert run.law is not law and run.law.name == "nn_stsmc"
    assert run.change({**run.flat, "control_law": "ftsmc"}, {"control_law"}) == "switch"
    assert run.law.name == "ftsmc" and run.switcher.outgoing is not None   # blended (0.1 s by default)
    assert run.change({**run.flat, "max_effort": 5.0}, {"max_effort"}) is None and run.max_effort == 5.0


def test_simulate_has_the_guard_too_a_refused_run_ends_early_and_diverged():
    sc = Scenario.paper("ftsmc", duration=0.2, **{"max_effort": 1.0})
    result = simulate(sc)
    verdict = result.verdict()
    assert result.run["controller_refused"] >= 2 and result.run["ended_early"] and verdict["diverged"]
    assert 1 <= len(result.t) < 201 and np.isnan(result.tau_cmd[-1]).all()   # the state kept, no command
    ok = simulate(Scenario.paper("ftsmc", duration=0.2)).verdict()
    assert not ok["diverged"] and ok["max_torque"] > 1.0 and not ok["over_effort_limit"]


# ----- the period: the time since the previous state -----------------------------------------------
def test_the_period_comes_from_the_stamps_clamped():
    from ftc_ros.run.controller_run import MAX_GAP_PERIODS
    _, run = make_run()
    ts = run.law.ts
    assert run.period(0) == ts                        # the first state: one period
    assert run.period(1_000_000) == ts                # one period later: exactly ts, as in lockstep
    assert run.period(4_000_000) == 3 * ts            # two states skipped: the time that passed
    assert run.period(3_000_000) == 0.0               # out of order: nothing to integrate
    assert run.period(5_000_000) == ts                # from the newest state seen
    assert run.period(1_005_000_000) == MAX_GAP_PERIODS * ts   # a long gap: clamped


def test_the_observer_over_two_periods_equals_two_periods():
    """Eq. 52's zero-order hold redone per period: one step over 2 Ts is two steps over Ts with the
    inputs held (the exact discretisation composes)."""
    from ftc_ros.laws.eso import ExtendedStateObserver
    one, two = (ExtendedStateObserver(3, 0.001, 3.0, 3.0, 1.0, 0.01) for _ in range(2))
    q0, q, f = np.zeros(3), np.array([0.1, -0.2, 0.3]), np.array([5.0, -1.0, 2.0])
    one.start(q0, q0), two.start(q0, q0)
    one.update(q, f, 0.002)
    two.update(q, f), two.update(q, f)
    assert np.allclose(one.z, two.z, rtol=1e-12, atol=1e-15) and not np.array_equal(one.z, q0)


def run_every(law_name, ts, spacing_periods, steps=400, period=None):
    """Step a law designed for ``ts`` on the reference sampled every ``spacing_periods`` ms (``period``:
    the time each step integrates over, else from the stamps)."""
    sc = Scenario.paper(law_name, duration=1.0)
    law = make_law(law_name, sc.model, sc.params, ts)
    run = ControllerRun(sc.model.joint_names, {**sc.params, "control_law": law_name},
                        lambda n, p: law, law=law)
    taus = []
    for k in range(steps):
        t_ns = k * spacing_periods * 1_000_000
        q, qd, qdd = sc.trajectory.samples(np.array([t_ns / 1e9]))
        state = sc.q0 + 0.01 * np.sin(k / 7.0), 0.05 * np.cos(np.arange(3) + k / 9.0)
        taus.append(run.update(t_ns, *state, Reference(q[0], qd[0], qdd[0]), period=period).tau)
    return np.array(taus)


def test_a_run_that_skips_every_other_state_integrates_as_a_law_at_twice_the_period():
    """A 1 ms law fed a state every 2 ms (realtime, skipping) integrates its observer, weights and
    integrals over 2 ms: exactly what the same law designed for 2 ms computes."""
    for law in ("aftc_stsmc", "nn_stsmc"):
        skipping, designed = run_every(law, 0.001, 2), run_every(law, 0.002, 2)
        fixed = run_every(law, 0.001, 2, period=0.001)   # integrating one period per state, as before
        assert np.array_equal(skipping, designed), law
        assert not np.allclose(skipping, fixed, rtol=1e-6, atol=0), law   # the period matters to these laws


def test_a_law_switched_in_during_the_fault_raises_no_false_alarm():
    """AFTC switched in at 12 s, during the fault on joint 2: its observer starts from zero under a fault,
    and its transient (and the blend's torque from the outgoing law) read as a disturbance on every joint.
    Its detector arms after the blend and detection.settle_time: only joint 2 is then declared; without the
    settle time joint 3 is too (the false alarm a user saw)."""
    from ftc_ros.run.scenario import Scenario
    from ftc_ros.run.simulator import simulate
    switch = ["12.0:/controller:control_law=aftc_stsmc"]

    def after_switch(**extra):
        run = simulate(Scenario.paper("nn_stsmc", duration=12.5, events=switch, **extra))
        return [(d["joint"], d["source"]) for d in run.detections if d["t"] >= 12.0]
    assert after_switch() == [("joint2", "observer")]
    assert ("joint3", "observer") in after_switch(**{"detection.settle_time": 0.0})

"""The controller's run in the core (ControllerRun): one implementation of what the controller decides,
driven by simulate and by controller_node alike."""

from __future__ import annotations

import numpy as np

from ftc_ros.controller_run import ControllerRun
from ftc_ros.laws import make_law
from ftc_ros.scenario import Scenario
from ftc_ros.simulator import simulate
from ftc_ros.trajectory import Reference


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

"""Baselines from outside the paper (laws/computed_torque.py, pd_gravity.py, super_twisting.py,
ndob_ct.py): each law's defining property, and all four on the paper's scenario."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from ftc_ros.laws import BASELINES, LAW_TITLES, LAWS, PAPER_LAWS, make_law
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.messages import Reference

QUIET = {"fault.enabled": False, "uncertainty.enabled": False}


def test_the_baselines_are_registered_beside_the_paper_laws_and_not_run_by_default():
    from ftc_ros.cli.core_commands import resolve_laws
    names = [cls.name for cls in BASELINES]
    assert names == ["computed_torque", "pd_gravity", "super_twisting", "ndob_ct"]
    assert all(n in LAWS and LAW_TITLES[n] for n in names)
    assert resolve_laws([]) == list(PAPER_LAWS) and set(names) <= set(resolve_laws(["all"]))
    for cls in BASELINES:   # each cites its source: authors and year in the module's docstring
        doc = sys.modules[cls.__module__].__doc__
        assert "Source:" in doc and any(str(year) in doc for year in range(1980, 2030)), cls.name


def test_computed_torque_tracks_the_nominal_model_up_to_the_hold():
    """e_ddot + Kd e_dot + Kp e = 0 from e(0) = 0 in continuous time: what error there is comes from
    holding the torque over a period, so it shrinks with the period."""
    err = {ts: np.abs((r := simulate(Scenario.paper("computed_torque", duration=2.0, control_period=ts, **QUIET))).q_ref
                      - r.q).max() for ts in (1e-3, 5e-4)}
    assert err[1e-3] < 1e-5 and err[5e-4] < 0.6 * err[1e-3], err


def test_pd_gravity_holds_a_set_point_with_exactly_the_gravity_torque(arm):
    law = make_law("pd_gravity", arm, {}, ts=1e-3)
    q = np.array([0.2, -0.4, 0.7])
    tau = law.step(0.0, q, np.zeros(3), Reference(q.copy(), np.zeros(3), np.zeros(3)))
    assert np.array_equal(tau, arm.gravity(q))   # e = 0, e_dot = 0: tau = G(q), nothing else


def test_super_twisting_integrates_sgn_s_over_the_time_since_the_last_sample(arm):
    law = make_law("super_twisting", arm, {}, ts=1e-3)
    g = law.gains
    q, qd = np.array([0.1, 0.2, 0.3]), np.zeros(3)
    ref = Reference(q + np.array([0.01, -0.02, 0.0]), np.zeros(3), np.zeros(3))
    law.step(0.0, q, qd, ref)
    assert np.array_equal(law.v, np.zeros(3))            # the first sample: nothing held yet
    law.step_over(0.002, 0.002, q, qd, ref)
    assert np.allclose(law.v, 0.002 * g.k2 * np.sign(law.signals()["S"]))


def test_the_disturbance_observer_finds_a_constant_torque():
    """A constant 20 Nm bias on joint 2 from t = 0 (Eq. 2 with rho = 0): d_hat -> [0, 20, 0] at
    rate exp(-c t); after 0.5 s (25 time constants) only the friction-free residual is left."""
    sc = Scenario.paper("ndob_ct", duration=0.5, **{"uncertainty.enabled": False, "fault.onset": 0.0,
                                                     "fault.rho.amplitude": 0.0, "fault.bias.form": "constant",
                                                     "fault.bias.offset": 20.0, "fault.joint": "joint2"})
    law = make_law("ndob_ct", sc.model, sc.params, sc.control_period)
    simulate(sc, law=law)
    assert np.allclose(law.signals()["d_hat"], [0.0, 20.0, 0.0], atol=0.2)


@pytest.mark.parametrize("law", [cls.name for cls in BASELINES])
def test_each_baseline_stays_finite_on_the_papers_scenario(law):
    verdict = simulate(Scenario.paper(law, duration=8.0)).verdict()
    assert not verdict["diverged"], verdict

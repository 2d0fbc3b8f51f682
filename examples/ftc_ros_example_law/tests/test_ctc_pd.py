"""Test template for a law plugin: registered, zero error on an exact model, converges, refuses bad gains."""

import numpy as np
import pytest

from ftc_ros.laws import LAWS, GainError, make_law
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.messages import Reference


def test_the_entry_point_registers_the_law():
    assert "ctc_pd" in LAWS and LAWS["ctc_pd"].__module__ == "ftc_ros_example_law.ctc_pd"


def test_on_the_reference_with_an_exact_model_the_torque_is_the_inverse_dynamics():
    sc = Scenario.paper("ctc_pd")
    law = make_law("ctc_pd", sc.model)
    q, qd, qdd = np.array([0.1, -0.2, 0.3]), np.array([0.5, 0.0, -0.1]), np.array([1.0, 2.0, -1.0])
    m, h = sc.model.inertia_and_bias(q, qd)
    assert np.allclose(law.step(0.0, q, qd, Reference(q, qd, qdd)), m @ qdd + h)


def test_without_fault_and_uncertainty_the_error_decays():
    sc = Scenario.paper("ctc_pd", duration=2.0, **{"fault.enabled": False, "uncertainty.enabled": False,
                                                   "initial_positions": [0.05, -0.05, 0.02]})
    run = simulate(sc)
    assert np.max(np.abs(run.e[-100:])) < 1e-4 * np.max(np.abs(run.e[:10]))


def test_bad_gains_are_refused_with_a_reason():
    sc = Scenario.paper("ctc_pd")
    with pytest.raises(GainError, match="ctc_pd.kp"):
        make_law("ctc_pd", sc.model, {"ctc_pd.kp": [-1.0]})

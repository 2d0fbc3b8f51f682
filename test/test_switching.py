"""Switching laws at run time (core): the new law starts reset; the blend removes the torque jump."""

import numpy as np
import pytest

from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

SWITCH_T = 6.0


@pytest.fixture(scope="module")
def switched():
    """AFTC (its observer compensating the fault) -> NN-S-TSMC at t = 6 s, abrupt and blended."""
    sc = Scenario.paper("aftc_stsmc", duration=6.5)
    return {bt: simulate(sc, switches=[(SWITCH_T, "nn_stsmc")], blend_time=bt) for bt in (0.0, 0.1)}


def _max_step_change(r, t0, t1):
    win = (r.t >= t0) & (r.t <= t1)
    return np.abs(np.diff(r.tau_cmd[win], axis=0)).max()


def test_switch_happens_at_the_sample(switched):
    r = switched[0.0]
    k = int(np.searchsorted(r.t, SWITCH_T))
    assert "phi_hat" in r.signals and np.any(r.signals["phi_hat"][k - 1] != 0)
    assert np.all(r.signals["phi_hat"][k:] == 0)  # the NN law has no observer: zero-filled from the switch on
    assert np.all(r.signals["weights"][:k] == 0) and np.all(r.signals["weights"][k] == 0)  # starts reset
    assert np.any(r.signals["weights"][k + 1] != 0)


def test_abrupt_switch_jumps_and_blend_does_not(switched):
    normal = _max_step_change(switched[0.0], 5.5, SWITCH_T - 0.01)
    abrupt = _max_step_change(switched[0.0], SWITCH_T - 0.01, SWITCH_T + 0.01)
    blended = _max_step_change(switched[0.1], SWITCH_T - 0.01, SWITCH_T + 0.2)
    assert abrupt > 5 * normal           # the observer's fault estimate vanishes at once
    assert blended < 1.1 * normal        # spread over 100 samples: no bigger than ordinary steps


def test_blended_switch_keeps_the_arm_on_track(switched):
    win = (switched[0.1].t >= SWITCH_T) & (switched[0.1].t <= SWITCH_T + 0.2)
    jolt = {bt: np.abs(np.diff(r.qd[win], axis=0)).max() for bt, r in switched.items()}
    assert jolt[0.1] < 0.5 * jolt[0.0]   # velocity change per sample (rad/s)
    assert np.abs(switched[0.1].e[win]).max() < np.abs(switched[0.0].e[win]).max()

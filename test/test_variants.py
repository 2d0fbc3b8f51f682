"""Robustified variants of the paper's laws, named apart: aftc_stsmc_aw (anti-windup) and
nn_stsmc_robust (leakage, dead zone, filtered rate). At their neutral settings they are the paper's
laws bit for bit; each does what it was made for."""

from __future__ import annotations

import numpy as np

from ftc_ros.laws import LAWS, PAPER_LAWS, VARIANTS, make_law
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.messages import Reference

NOISE = {"sensor.enabled": True, "sensor.noise_sd": 0.001, "sensor.velocity_noise_sd": 0.01}


def test_the_variants_are_registered_apart_from_the_papers_laws():
    names = [cls.name for cls in VARIANTS]
    assert names == ["aftc_stsmc_aw", "nn_stsmc_robust", "pftc_stsmc_bl"]
    assert all(n in LAWS and n not in PAPER_LAWS for n in names)
    assert [LAWS[n].base_law for n in names] == ["aftc_stsmc", "nn_stsmc", "pftc_stsmc"]   # the benchmark's groups


def test_at_their_neutral_settings_they_are_the_papers_laws_bit_for_bit():
    assert np.array_equal(simulate(Scenario.paper("aftc_stsmc", duration=2.0)).q,
                          simulate(Scenario.paper("aftc_stsmc_aw", duration=2.0)).q)   # no limit by default
    neutral = {"nn_stsmc_robust.leakage": 0.0, "nn_stsmc_robust.dead_zone": 0.0, "nn_stsmc_robust.rate_filter": 0.0}
    assert np.array_equal(simulate(Scenario.paper("nn_stsmc", duration=2.0)).q,
                          simulate(Scenario.paper("nn_stsmc_robust", duration=2.0, **neutral)).q)


def test_anti_windup_clips_and_holds_the_integral_while_clipped(arm):
    law = make_law("aftc_stsmc_aw", arm, {"aftc_stsmc_aw.torque_limit": [1.0]}, ts=1e-3)
    q, qd = np.array([0.1, 0.2, 0.3]), np.zeros(3)
    ref = Reference(q + 0.05, np.zeros(3), np.zeros(3))
    for k in range(3):
        tau = law.step_over(1e-3, k * 1e-3, q, qd, ref)
        assert np.all(np.abs(tau) <= 1.0)
    assert np.array_equal(law.integral, np.zeros(3))   # clipped every step: Eq. 49's integral held


def test_the_robust_network_survives_the_encoder_noise_the_papers_diverges_on():
    paper = simulate(Scenario.paper("nn_stsmc", duration=10.0, **NOISE)).verdict()
    robust = simulate(Scenario.paper("nn_stsmc_robust", duration=10.0, **NOISE)).verdict()
    assert paper["diverged"] and not robust["diverged"] and robust["mse_sum"] < 1e-2


def test_the_boundary_layer_relay_is_the_literal_one_outside_it_and_stops_the_chatter():
    """tau2 = w S / max(||S||, phi): outside the layer Eq. 19's unit-vector relay; in the paper's scenario
    the torque increment no longer changes sign almost every sample (the literal law's period-2 cycle)."""
    literal, layered = make_law("pftc_stsmc", _arm()), make_law("pftc_stsmc_bl", _arm(), {"pftc_stsmc_bl.phi": 0.5})
    s, w = np.array([[0.6, 0.8, 0.0]]), np.array([[10.0]])
    norm = np.linalg.norm(s, axis=-1)[..., None]
    assert np.array_equal(literal.relay(s, norm, w), layered.relay(s, norm, w))        # ||S|| = 1 >= phi
    assert np.allclose(layered.relay(0.1 * s, 0.1 * norm, w), 10.0 * 0.1 * s / 0.5)    # inside: w S / phi
    flips = []
    for law in ("pftc_stsmc", "pftc_stsmc_bl"):
        d = np.diff(simulate(Scenario.paper(law, duration=3.0)).tau_cmd, axis=0)
        flips.append(np.mean(d[1:] * d[:-1] < 0))
    assert flips[0] > 0.5 and flips[1] < 0.05


def _arm():
    return Scenario.paper("pftc_stsmc", duration=0.1).model

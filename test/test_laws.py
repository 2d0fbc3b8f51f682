"""The four laws: helpers, gain validation, closed-loop behaviour and the NN's Lyapunov function."""

import dataclasses

import numpy as np
import pytest

from ftc_ros.laws import BASELINES, LAWS, PAPER_LAWS, GainError, make_law
from ftc_ros.laws.base import power_rate, sig_power, switching
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.messages import Reference


def test_sig_power_is_odd_and_fractional():
    x = np.array([-0.25, 0.0, 0.25])
    assert np.allclose(sig_power(x, 0.5), [-0.5, 0.0, 0.5])


def test_power_rate_is_clipped_and_finite_at_zero():
    out = power_rate(np.array([0.0, 0.0, 1e-9, 0.5]), np.array([0.0, 1.0, -1.0, 0.1]), 0.6, 0.3)
    assert np.allclose(out, [0.0, 0.3, -0.3, 0.6 * 0.5**-0.4 * 0.1])


def test_remark2_modes():
    s = np.array([-2.0, 0.4, 1.0])
    assert np.allclose(switching(s, 0.8), [-0.8, 0.4, 0.8])
    assert np.allclose(switching(s, 0.8, "boundary_layer"), [-1.0, 0.5, 1.0])


@pytest.mark.parametrize("name", PAPER_LAWS)
def test_gain_validation_refuses_with_reason(arm, name):
    with pytest.raises(GainError, match="3 values"):
        make_law(name, arm, {f"{name}.lam": [0.6, 0.6]})
    with pytest.raises(GainError, match="in \\(0, 1\\)"):
        make_law(name, arm, {f"{name}.lam": 1.5})
    with pytest.raises(GainError, match="finite"):
        make_law(name, arm, {f"{name}.delta": float("nan")})
    with pytest.raises(GainError, match="unknown gain"):
        make_law(name, arm, {f"{name}.kp": 1.0})


@pytest.mark.parametrize("name", [cls.name for cls in BASELINES])
def test_a_baseline_refuses_bad_gains_with_reason(arm, name):
    vector = next(f.name for f in dataclasses.fields(LAWS[name].Gains) if f.metadata.get("vector"))
    with pytest.raises(GainError, match="3 values"):
        make_law(name, arm, {f"{name}.{vector}": [1.0, 2.0]})
    with pytest.raises(GainError, match="> 0|positive"):
        make_law(name, arm, {f"{name}.{vector}": -1.0})
    with pytest.raises(GainError, match="unknown gain"):
        make_law(name, arm, {f"{name}.lam": 0.5})


def test_unknown_law_lists_valid_ones(arm):
    with pytest.raises(GainError, match="ftsmc, aftc_stsmc, pftc_stsmc, nn_stsmc"):
        make_law("pid", arm)


@pytest.fixture(scope="module")
def unfaulted_runs():
    """Each law from a 0.05 rad initial error, no fault, no uncertainty, 4 s."""
    out = {}
    for name in LAWS:
        sc = Scenario.paper(name, duration=4.0, **{"fault.enabled": False, "uncertainty.enabled": False,
                                                     "initial_positions": [0.05, -0.05, 0.05]})
        out[name] = simulate(sc)
    return out


@pytest.mark.parametrize("name", LAWS)
def test_error_decays_without_fault(unfaulted_runs, name):
    r = unfaulted_runs[name]
    e0 = np.abs(r.e[0]).max()
    assert e0 == pytest.approx(0.05)
    assert np.abs(r.e[r.t >= 3.0]).max() < 0.1 * e0


@pytest.mark.parametrize("name", ["ftsmc", "aftc_stsmc", "nn_stsmc"])
def test_sliding_variable_shrinks_after_transient(unfaulted_runs, name):
    s = np.abs(unfaulted_runs[name].signals["S"])
    t = unfaulted_runs[name].t
    assert s[t >= 3.0].max() < 0.1 * s[t <= 0.2].max()


def test_pftc_sliding_variable_settles_into_the_relay_band(unfaulted_runs, arm):
    """Eq. 19's tau2 = w S/||S|| is discontinuous: sampled at Ts it makes S chatter, each step
    moving S by about Ts M^-1 tau2. S settles into that band, not to zero (docs/reproduction.md)."""
    r = unfaulted_runs["pftc_stsmc"]
    late = r.t >= 3.0
    m_inv = max(np.linalg.norm(np.linalg.inv(arm.inertia(q)), 2) for q in r.q[late][::100])
    band = 1e-3 * m_inv * np.linalg.norm(r.signals["tau2"][late], axis=1).max()
    s_late = np.linalg.norm(r.signals["S"][late], axis=1)
    assert s_late.max() < band
    assert s_late.max() > 0.1 * band  # it really chatters: the band is not an empty bound


def test_nn_update_decreases_lyapunov_function_frozen_state(arm):
    """V = S^T S / 2 + eta/2 sum ||W~_i||^2 (Eq. 38): with the corrected update (errata.md) the
    cross term of V_dot cancels exactly, leaving V_dot = -S^T K sat(S) <= 0 (Eq. 44, eps = 0)."""
    law = make_law("nn_stsmc", arm, {}, ts=1e-3)
    g = law.gains
    rng = np.random.default_rng(3)
    w_true = rng.normal(0, 2.0, law.network.weights.shape)
    law.network.weights[:] = rng.normal(0, 2.0, w_true.shape)
    q, qd = np.array([0.1, -0.2, 0.3]), np.array([0.05, -0.02, 0.01])
    ref = Reference(q + np.array([0.004, -0.002, 0.003]), qd + np.array([0.001, 0.002, -0.001]), np.zeros(3))
    w_before = law.network.weights.copy()
    tau = law.step(0.0, q, qd, ref)
    sig = law.signals()
    assert np.array_equal(law.network.weights, w_before)   # the torque came from the current weights
    law.step(law.ts, q, qd, ref)   # the update over the period since the sample, before the next torque
    w_dot = (law.network.weights - w_before) / law.ts
    # true lumped disturbance of the frozen state, representable by the network (epsilon = 0)
    st = law.surface(q, qd, ref)
    basis = law.network.basis(st.eps, st.eps_dot)
    zeta = np.einsum("ij,ij->i", w_true, basis)
    m, h = arm.inertia_and_bias(q, qd)
    qdd = np.linalg.solve(m, tau - h - zeta)
    d_eps_pow = g.lam * np.abs(st.eps) ** (g.lam - 1) * st.eps_dot
    assert np.all(np.abs(d_eps_pow) < g.u_s)  # Remark 1 inactive: the law's derivative is exact here
    s_dot = ref.qdd - qdd + g.alpha * d_eps_pow + g.beta * st.e_dot
    w_tilde = w_true - w_before
    v_dot = sig["S"] @ s_dot + g.eta * np.sum(w_tilde * -w_dot)
    expected = -sig["S"] @ (g.k * switching(sig["S"], g.delta))
    assert v_dot == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert v_dot < 0
    # the printed update (dW/dt = -eta S^T M^-1 Psi) leaves the cross term, and V can grow
    printed = -g.eta * np.linalg.solve(m, sig["S"])[:, None] * basis
    assert sig["S"] @ s_dot + g.eta * np.sum(w_tilde * -printed) != pytest.approx(expected, rel=1e-3)


def test_gain_change_keeps_the_law_state(arm):
    """The controller's gain change builds a new law that continues from the old one's state."""
    sc = Scenario.paper("nn_stsmc", duration=0.2, **{"fault.enabled": False})
    old = make_law("nn_stsmc", arm, sc.params)
    simulate(sc, law=old)
    assert np.any(old.network.weights != 0)
    new = make_law("nn_stsmc", arm, {**sc.params, "nn_stsmc.eta": 0.02})
    new.take_state_from(old)
    assert np.array_equal(new.network.weights, old.network.weights) and new.gains.eta == 0.02
    aftc_old = make_law("aftc_stsmc", arm, sc.params)
    simulate(Scenario.paper("aftc_stsmc", duration=0.2), law=aftc_old)
    aftc_new = make_law("aftc_stsmc", arm, {**sc.params, "aftc_stsmc.k1": 90.0})
    aftc_new.take_state_from(aftc_old)
    assert aftc_new.observer.initialised and np.array_equal(aftc_new.observer.z, aftc_old.observer.z)
    assert np.array_equal(aftc_new.integral, aftc_old.integral)


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")   # the gufunc's own flag
def test_solve_is_numpys_solve_bit_for_bit_and_still_refuses_a_singular_matrix():
    """laws.base.solve skips np.linalg.solve's wrapper, not its LAPACK call (same bits)."""
    from ftc_ros.arm.linalg import solve
    rng = np.random.default_rng(7)
    for _ in range(200):
        a = rng.normal(size=(3, 3))
        m, b = a @ a.T + 0.1 * np.eye(3), rng.normal(size=3)
        assert np.array_equal(solve(m, b), np.linalg.solve(m, b))
    with pytest.raises(np.linalg.LinAlgError):
        solve(np.zeros((3, 3)), np.ones(3))

"""Batched runs: one law instance stepping B runs at once gives each row the single run's bits."""

import numpy as np
import pytest

from ftc_ros.arm.trajectory import Reference
from ftc_ros.laws import LAWS, make_law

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

"""Chebyshev basis and the orthogonal network (Eq. 8, 29-32)."""

import numpy as np

from ftc_ros.laws.chebyshev import ChebyshevNetwork, chebyshev, normalise


def test_recurrence_matches_cos_k_arccos():
    x = np.linspace(-1, 1, 101)
    t = chebyshev(x, 6)
    for k in range(7):
        assert np.allclose(t[:, k], np.cos(k * np.arccos(x)), atol=1e-12)


def test_low_orders_match_eq31():
    x = np.array([-0.7, 0.1, 0.9])
    t = chebyshev(x, 3)
    assert np.allclose(t[:, 2], 2 * x**2 - 1) and np.allclose(t[:, 3], 4 * x**3 - 3 * x)


def test_normalise_maps_bounds_and_clips():
    assert np.allclose(normalise(np.array([-0.05, 0.0, 0.05, 0.2]), -0.05, 0.05), [-1, 0, 1, 1])
    assert np.allclose(normalise(np.array([2.0, 4.0]), 2.0, 4.0), [-1, 1])


def test_basis_is_tensor_product_of_both_inputs():
    net = ChebyshevNetwork(n=2, order=3, bound_eps=0.05, bound_eps_dot=0.5)
    eps, eps_dot = np.array([0.01, -0.2]), np.array([0.25, 0.1])
    psi = net.basis(eps, eps_dot)
    assert psi.shape == (2, 16)
    x1, x2 = 0.01 / 0.05, 0.25 / 0.5
    expected = [np.cos(j * np.arccos(x1)) * np.cos(k * np.arccos(x2)) for j in range(4) for k in range(4)]
    assert np.allclose(psi[0], expected)
    # joint 2: eps = -0.2 is outside the bound and clips to -1, where T_j(-1) = (-1)^j
    t_eps_dot = chebyshev(np.array([0.1 / 0.5]), 3)[0]
    assert np.allclose(psi[1].reshape(4, 4), np.outer([1, -1, 1, -1], t_eps_dot))


def test_zero_weights_give_zero_output():
    net = ChebyshevNetwork(n=3, order=3, bound_eps=0.05, bound_eps_dot=0.5)
    psi = net.basis(np.ones(3) * 0.01, np.ones(3) * 0.1)
    assert np.all(net.output(psi) == 0)

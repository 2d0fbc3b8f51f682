"""Synchronization matrix T of Eq. 11-12 (errata.md: cyclic neighbours), checked by hand."""

import numpy as np
import pytest

from ftc_ros.laws.sync import sync_matrix


def test_n3_paper_gains_is_7I_minus_2_ones():
    assert np.array_equal(sync_matrix([2.0, 2.0, 2.0]), 7 * np.eye(3) - 2 * np.ones((3, 3)))


def test_n3_distinct_gains_row_by_row_from_eq11():
    p1, p2, p3 = 1.5, 2.0, 3.0
    expected = np.array([
        [1 + p1 * p3, -p1, -p1],   # eps1 = (1 + psi1 psi3) e1 - psi1 e2 - psi1 e3
        [-p2, 1 + p2 * p1, -p2],   # eps2 = (1 + psi2 psi1) e2 - psi2 e3 - psi2 e1
        [-p3, -p3, 1 + p3 * p2],   # eps3 = (1 + psi3 psi2) e3 - psi3 e1 - psi3 e2
    ])
    assert np.allclose(sync_matrix([p1, p2, p3]), expected, rtol=0, atol=1e-15)


def test_n4_neighbours_are_cyclic():
    p = np.array([1.0, 2.0, 3.0, 4.0])
    expected = np.array([
        [1 + p[0] * p[3], -p[0], 0, -p[0]],
        [-p[1], 1 + p[1] * p[0], -p[1], 0],
        [0, -p[2], 1 + p[2] * p[1], -p[2]],
        [-p[3], 0, -p[3], 1 + p[3] * p[2]],
    ])
    assert np.allclose(sync_matrix(p), expected, rtol=0, atol=1e-15)


def test_equal_errors_give_equal_sync_errors():
    e = np.full(4, 0.3)
    eps = sync_matrix([2.0] * 4) @ e
    assert np.allclose(eps, eps[0]) and eps[0] == pytest.approx(0.3 * (1 + 4 - 4))


def test_paper_T_is_invertible_so_eps_zero_means_e_zero():
    assert abs(np.linalg.det(sync_matrix([2.0] * 3))) > 1.0


def test_single_joint_refused():
    with pytest.raises(ValueError, match="n >= 2"):
        sync_matrix([2.0])

"""Chebyshev orthogonal neural network, paper Section 2.3 and Eq. 27-33.

One two-input network per joint i (errata.md): input X_i = [epsilon_i, epsilon_dot_i] (Eq. 28),
each input normalised to [-1, 1] (Eq. 29, read as x <- (2x - (b + a)) / (b - a), then clipped),
basis Psi_i = tensor product of Chebyshev polynomials T_0..T_m of the two inputs (Eq. 8, 30,
31: (m + 1)^2 functions, 16 for m = 3), output zeta_hat_i = W_i^T Psi_i (Eq. 32, 37).
"""

from __future__ import annotations

import numpy as np


def chebyshev(x: np.ndarray, order: int) -> np.ndarray:
    """T_0(x)..T_order(x) by the recurrence of Eq. 31; x shape (..., k) -> (..., k, order + 1)."""
    x = np.asarray(x, dtype=float)
    out = np.empty((*x.shape, order + 1))
    out[..., 0] = 1.0
    if order >= 1:
        out[..., 1] = x
    for m in range(1, order):
        out[..., m + 1] = 2.0 * x * out[..., m] - out[..., m - 1]
    return out


def normalise(x: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Eq. 29: map [lower, upper] onto [-1, 1], clipping values outside."""
    return np.minimum(np.maximum((2.0 * x - (upper + lower)) / (upper - lower), -1.0), 1.0)


class ChebyshevNetwork:
    """n independent two-input ONNs; weights W of shape (..., n, (order + 1)^2), W(0) = 0."""

    def __init__(self, n: int, order: int, bound_eps: float, bound_eps_dot: float):
        if order < 1:
            raise ValueError(f"Chebyshev order must be >= 1, got {order}")
        self.n, self.order = n, order
        self.upper = np.array([bound_eps, bound_eps_dot], dtype=float)
        self._bounds = (float(bound_eps), float(bound_eps_dot))
        self.reset()

    def reset(self, batch: tuple[int, ...] = ()) -> None:
        """W = 0, of shape (*batch, n, (order + 1)^2) (``batch``: the leading shape of a batch of runs)."""
        self.weights = np.zeros((*batch, self.n, (self.order + 1) ** 2))

    def basis(self, eps: np.ndarray, eps_dot: np.ndarray) -> np.ndarray:
        """Psi_i(X_i) for every joint, shape (..., n, (order + 1)^2)."""
        b_eps, b_dot = self._bounds
        x = np.concatenate((normalise(eps, -b_eps, b_eps), normalise(eps_dot, -b_dot, b_dot)), axis=-1)
        t = chebyshev(x, self.order)   # rows 0..n-1: eps, n..2n-1: eps_dot
        n = self.n
        return (t[..., :n, :, None] * t[..., n:, None, :]).reshape(*t.shape[:-2], n, -1)

    def output(self, psi: np.ndarray) -> np.ndarray:
        """zeta_hat_i = W_i^T Psi_i, shape (..., n)."""
        return np.einsum("...ij,...ij->...i", self.weights, psi)

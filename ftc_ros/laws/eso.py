"""Extended state observer of the AFTC S-TSMC baseline, paper Eq. 52 (with errata.md).

Per joint, with x1 = q, f_hat = M^-1(q) (tau - H(q, x2_hat)):

    x1_hat' = x2_hat + (a1/eps)   (x1 - x1_hat)
    x2_hat' = f_hat + (a2/eps^2) (x1 - x1_hat) + phi_hat
    phi_hat' =        (a3/eps^3) (x1 - x1_hat)       (the paper prints a1/eps^3)

phi_hat estimates phi = -M^-1 zeta. The observer is linear in its state z = [x1_hat, x2_hat,
phi_hat] with inputs u = [x1, f_hat]; it is discretised exactly over the time between two
samples with u held (zero-order hold): once for the control period Ts, and again for any other
period a realtime run brings (a skipped state; cached). a1 = a2 = 3, a3 = 1 puts all error poles
at -1/eps.
"""

from __future__ import annotations

import numpy as np


def expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring with a Taylor series (small matrices)."""
    norm = np.linalg.norm(a, 1)
    squarings = max(0, int(np.ceil(np.log2(norm))) + 1) if norm > 0.5 else 0
    scaled = a / 2.0**squarings
    term = np.eye(a.shape[0])
    result = term.copy()
    for k in range(1, 20):
        term = term @ scaled / k
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def zoh_discretise(a: np.ndarray, b: np.ndarray, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """(Ad, Bd) of x' = A x + B u with u held over ts."""
    n, m = b.shape
    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = a * ts, b * ts
    e = expm(aug)
    return e[:n, :n], e[:n, n:]


class ExtendedStateObserver:
    """Eq. 52 for n joints, state arrays x1_hat, x2_hat, phi_hat of shape (..., n)."""

    def __init__(self, n: int, ts: float, a1: float, a2: float, a3: float, eps: float):
        l1, l2, l3 = a1 / eps, a2 / eps**2, a3 / eps**3
        a = np.array([[-l1, 1.0, 0.0], [-l2, 0.0, 1.0], [-l3, 0.0, 0.0]])
        b = np.array([[l1, 0.0], [l2, 1.0], [l3, 0.0]])
        self.ts, self._a, self._b = ts, a, b
        self.ad, self.bd = zoh_discretise(a, b, ts)
        self._other: dict[float, tuple[np.ndarray, np.ndarray]] = {}   # (Ad, Bd) of other periods
        self.n = n
        self.reset()

    def reset(self, batch: tuple[int, ...] = ()) -> None:
        """State zero, uninitialised: the next :meth:`start` sets it from the arm's state. ``batch``:
        the leading shape of a batch of runs (the state is then (*batch, 3, n))."""
        self.z = np.zeros((*batch, 3, self.n))
        self._inputs = np.zeros((*batch, 2, self.n))   # [q, f_hat], reused each period
        self.initialised = False

    def start(self, q: np.ndarray, qd: np.ndarray) -> None:
        """x1_hat = q(0), x2_hat = q_dot(0), phi_hat = 0."""
        self.z[..., 0, :], self.z[..., 1, :], self.z[..., 2, :] = q, qd, 0.0
        self.initialised = True

    @property
    def x2_hat(self) -> np.ndarray:
        """The estimate of q_dot."""
        return self.z[..., 1, :]

    @property
    def phi_hat(self) -> np.ndarray:
        """The estimate of phi = -M^-1 zeta (Eq. 52)."""
        return self.z[..., 2, :]

    def update(self, q: np.ndarray, f_hat: np.ndarray, period: float | None = None) -> None:
        """Advance over ``period`` (default: the control period) with q and f_hat held."""
        self._inputs[..., 0, :], self._inputs[..., 1, :] = q, f_hat
        ad, bd = self.ad, self.bd
        if period is not None and period != self.ts:
            ad, bd = self.discretised(period)
        self.z = ad @ self.z + bd @ self._inputs

    def discretised(self, period: float) -> tuple[np.ndarray, np.ndarray]:
        """(Ad, Bd) over ``period`` (cached: a realtime run's gaps repeat a few values)."""
        if period not in self._other:
            if len(self._other) >= 64:
                self._other.clear()
            self._other[period] = zoh_discretise(self._a, self._b, period)
        return self._other[period]

"""Unknown dynamics and disturbance Xi of Eq. 1, in the form of the paper's Eq. 46.

    Xi_i = c_i sgn(q_i) + b_i q_dot_i,   c = [0.2, 0.3, 0.32], b = [0.3, 0.3, 0.2]

Xi sits on the left of Eq. 1 (errata.md): q_ddot = M^-1 ((I - rho) tau + f - Xi - H); sgn(0) = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PAPER_COULOMB = (0.2, 0.3, 0.32)
PAPER_VISCOUS = (0.3, 0.3, 0.2)


@dataclass(frozen=True)
class Uncertainty:
    """Coulomb-like and viscous terms per joint; shape (n,) each."""

    coulomb: np.ndarray
    viscous: np.ndarray

    def __post_init__(self):
        c, b = np.asarray(self.coulomb, float), np.asarray(self.viscous, float)
        if c.shape != b.shape or c.ndim != 1:
            raise ValueError(f"coulomb and viscous must be vectors of one length, got {c.shape} and {b.shape}")
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(b))):
            raise ValueError("uncertainty coefficients must be finite")
        object.__setattr__(self, "coulomb", c)
        object.__setattr__(self, "viscous", b)

    def __call__(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Xi(q, q_dot), shape (n,)."""
        return self.coulomb * np.sign(q) + self.viscous * qd

    @classmethod
    def paper(cls) -> Uncertainty:
        """Eq. 46 ("0.3 2" read as 0.32)."""
        return cls(np.array(PAPER_COULOMB), np.array(PAPER_VISCOUS))

    @classmethod
    def none(cls, n: int) -> Uncertainty:
        """Xi = 0 for n joints."""
        return cls(np.zeros(n), np.zeros(n))

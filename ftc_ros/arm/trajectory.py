"""Reference trajectories q_d(t) with derivatives; the paper's Eq. 45 by default.

    q_di(t) = A_i cos(omega t) + c_i,   A = [0.5, 0.3, 0.2], omega = 1/2, c = -A      (Eq. 45)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..wire.messages import Reference


@dataclass(frozen=True)
class CosineTrajectory:
    """q_d(t) = amplitude cos(omega t + phase) + offset, per joint (Eq. 45 with the defaults)."""

    amplitude: np.ndarray
    omega: float = 0.5
    offset: np.ndarray | None = None
    phase: float = 0.0

    def __post_init__(self):
        a = np.asarray(self.amplitude, float)
        object.__setattr__(self, "amplitude", a)
        object.__setattr__(self, "offset", -a if self.offset is None else np.asarray(self.offset, float))

    @property
    def n(self) -> int:
        return self.amplitude.size

    def __call__(self, t: float) -> Reference:
        arg = self.omega * t + self.phase
        c, s = np.cos(arg), np.sin(arg)
        a, w = self.amplitude, self.omega
        return Reference(a * c + self.offset, -a * w * s, -a * w * w * c)

    def samples(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_d, q_d_dot, q_d_ddot) at many times at once, shape (m, n) each: the same operations,
        in the same order, as :meth:`__call__` (the simulator and the trajectory node use this)."""
        arg = self.omega * np.asarray(t, float) + self.phase
        c, s = np.cos(arg)[:, None], np.sin(arg)[:, None]
        a, w = self.amplitude, self.omega
        return a * c + self.offset, -a * w * s, -a * w * w * c

    @classmethod
    def paper(cls) -> CosineTrajectory:
        """Eq. 45."""
        return cls(np.array([0.5, 0.3, 0.2]), omega=0.5)


def window_periods(horizon: float, control_period: float) -> int:
    """Control periods per ``/reference`` window (at least 2): what the trajectory node sends each time,
    and what a recorder counts its windows by."""
    return max(2, int(round(horizon / control_period)))

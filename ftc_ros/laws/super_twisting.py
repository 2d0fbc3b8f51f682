"""Baseline from outside the paper: super-twisting sliding mode control (second order SMC).

    s = e_dot + c e
    tau = M(q) (q_d_ddot + c e_dot + k1 |s|^(1/2) sgn(s) + v) + H(q, q_dot),   v_dot = k2 sgn(s)

Source: the super-twisting algorithm of A. Levant, "Sliding order and sliding accuracy in sliding
mode control", *Int. J. Control* 58(6), 1993, pp. 1247-1263, with the Lyapunov gain conditions of
J. A. Moreno and M. Osorio, "Strict Lyapunov functions for the super-twisting algorithm", *IEEE
Trans. Automatic Control* 57(4), 2012, pp. 1035-1040, applied per joint on top of computed torque
(the nominal model cancelled, the fault and the friction left to the twisting terms). The
discontinuity sits under the integral (v), so the torque is continuous: the algorithm's answer to
the chattering that Eq. 19's relay shows at 1 ms. v advances over the time since the previous
sample (``dt``), before the torque, as the paper's integrators do (docs/errata.md point 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import ControlLaw, matvec, vector_field


#: Defaults: the tuner's on the paper's scenario (`ftc-ros tune --law super_twisting --trials 12 --duration 8`,
#: started from the textbook values of the docstring), rounded to 4 digits.
@dataclass(frozen=True)
class SuperTwistingGains:
    """Surface slope and the two twisting gains per joint (acceleration units: M(q) scales them; the tuner
    started from c 20, k1 15, k2 200)."""

    c: np.ndarray = vector_field([160.5], doc="sliding surface slope c [1/s]")
    k1: np.ndarray = vector_field([121.5], doc="gain k1 of |s|^(1/2) sgn(s) [rad^(1/2)/s^(3/2)]")
    k2: np.ndarray = vector_field([171.3], doc="gain k2 of the integral of sgn(s) [rad/s^3]")


class SuperTwisting(ControlLaw):
    """Super-twisting SMC on computed torque. Signals: ``e``, ``S`` (shape (n,))."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "super_twisting"
    title = "Super-twisting SMC"
    equations = "Levant 1993; Moreno and Osorio 2012"
    Gains = SuperTwistingGains

    def __init__(self, model, gains, ts):
        super().__init__(model, gains, ts)
        self.v = self.zeros(self.n)
        self.held: np.ndarray | None = None   # sgn(s) of the last sample

    def reset(self):
        """v = 0, nothing held."""
        super().reset()
        self.v = self.zeros(self.n)
        self.held = None

    def step(self, t, q, qd, ref):
        """v over ``dt`` with the last sample's sgn(s), then tau = M (q_d_ddot + c e_dot + k1 [s]^(1/2) + v) + H."""
        g = self.gains
        if self.held is not None:
            self.v = self.v + self.dt * g.k2 * self.held
        m, h = self.model.inertia_and_bias(q, qd)
        e, ed = ref.q - q, ref.qd - qd
        s = ed + g.c * e
        sign = np.sign(s)
        self.held = sign
        self._signals = {"e": e, "S": s}
        return matvec(m, ref.qdd + g.c * ed + g.k1 * np.sqrt(np.abs(s)) * sign + self.v) + h

    def state_arrays(self):
        """The twisting integral v (kept across a gain change)."""
        return {"v": self.v}

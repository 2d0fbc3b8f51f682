"""Baseline from outside the paper: computed torque with a PD outer loop on the nominal model.

    tau = M(q) (q_d_ddot + Kd e_dot + Kp e) + H(q, q_dot),   e = q_d - q

Source: the computed-torque (inverse dynamics) controller of B. Siciliano, L. Sciavicco, L. Villani
and G. Oriolo, *Robotics: Modelling, Planning and Control*, Springer 2009, Sec. 8.5.2 (also M. W.
Spong, S. Hutchinson and M. Vidyasagar, *Robot Modeling and Control*, Wiley 2006, Sec. 8.3). With
the exact model the error obeys e_ddot + Kd e_dot + Kp e = 0; it has no robust term, so the
fault (Eq. 55) and the friction (Eq. 46) show in its error, which is what a baseline is for.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import ControlLaw, matvec, vector_field


#: Defaults: the tuner's on the paper's scenario (`ftc-ros tune --law computed_torque --trials 12 --duration 8`,
#: started from the textbook values of the docstring), rounded to 4 digits.
@dataclass(frozen=True)
class ComputedTorqueGains:
    """The outer loop's stiffness and damping per joint (the tuner started from Kp 400, Kd 40: a double pole at
    -20 rad/s)."""

    kp: np.ndarray = vector_field([3591.0], doc="proportional gain Kp [1/s^2]")
    kd: np.ndarray = vector_field([9.252], doc="derivative gain Kd [1/s]")


class ComputedTorque(ControlLaw):
    """Computed torque + PD. Signals: ``e`` (shape (n,))."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "computed_torque"
    title = "Computed torque + PD"
    equations = "Siciliano et al. 2009, Sec. 8.5.2"
    Gains = ComputedTorqueGains

    def step(self, t, q, qd, ref):
        """tau = M (q_d_ddot + Kd e_dot + Kp e) + H on the nominal model."""
        g = self.gains
        m, h = self.model.inertia_and_bias(q, qd)
        e, ed = ref.q - q, ref.qd - qd
        self._signals = {"e": e}
        return matvec(m, ref.qdd + g.kd * ed + g.kp * e) + h

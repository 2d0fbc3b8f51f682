"""Computed-torque PD control, the textbook baseline, as an ftc_ros law plugin.

    tau = M(q) (q_d_ddot + kd e_dot + kp e) + H(q, q_dot),   e = q_d - q

With an exact model the error obeys e_ddot + kd e_dot + kp e = 0 (no fault, no uncertainty):
poles at the roots of s^2 + kd s + kp. It has no robust term, so the paper's fault (Eq. 55)
and friction (Eq. 46) show up in its tracking error, which is the point of comparing with it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ftc_ros.laws.base import ControlLaw, vector_field


@dataclass(frozen=True)
class ComputedTorquePdGains:
    """Per-joint stiffness and damping of the error dynamics."""

    kp: np.ndarray = vector_field([400.0], doc="proportional gain kp [1/s^2]")
    kd: np.ndarray = vector_field([40.0], doc="derivative gain kd [1/s]")


class ComputedTorquePd(ControlLaw):
    """Computed-torque PD. Signals: ``e`` (shape (n,))."""

    name = "ctc_pd"                       # = the entry point's name
    title = "Computed-torque PD"          # shown in tables and figures
    equations = "computed torque, e.g. Siciliano et al., Robotics, Sec. 8.5.2"
    Gains = ComputedTorquePdGains

    def step(self, t, q, qd, ref):
        g = self.gains
        m, h = self.model.inertia_and_bias(q, qd)
        e, ed = ref.q - q, ref.qd - qd
        self._signals = {"e": e}
        return m @ (ref.qdd + g.kd * ed + g.kp * e) + h

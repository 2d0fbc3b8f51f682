"""Baseline from outside the paper: a nonlinear disturbance observer with computed torque.

The arm with an unknown torque d (the fault, the friction): M(q) q_ddot + H(q, q_dot) = tau + d.

    d_hat = z + c M(q) q_dot                                   (c > 0: the observer's bandwidth)
    z_dot = -c z + c (H(q, q_dot) - tau - c M(q) q_dot)        (the observer for a slowly varying d)
    tau = M(q) (q_d_ddot + Kd e_dot + Kp e) + H(q, q_dot) - d_hat

Source: W.-H. Chen, D. J. Ballance, P. J. Gawthrop and J. O'Reilly, "A nonlinear disturbance
observer for robotic manipulators", *IEEE Trans. Industrial Electronics* 47(4), 2000, pp. 932-938,
with L(q, q_dot) = c I and p(q, q_dot) = c M(q) q_dot. For a constant d the estimate error
decays as exp(-c t). The observer state z advances over the time since the previous sample
(``dt``, explicit Euler) with the previous sample's H, M q_dot and torque held, before the torque.
The d_hat it subtracts is published as ``d_hat`` (the residual of fault detection).

(Chen et al. choose L = X^-1 M^-1 for the exact cancellation of M's time derivative; with L = c I
the estimate carries an error proportional to dM/dt q_dot, small at the paper's speeds.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import ControlLaw, matvec, scalar_field, vector_field


#: Defaults: the tuner's on the paper's scenario (`ftc-ros tune --law ndob_ct --trials 12 --duration 8`,
#: started from the textbook values of the docstring), rounded to 4 digits.
@dataclass(frozen=True)
class NdobGains:
    """The outer PD loop per joint and the observer's bandwidth (the tuner started from Kp 400, Kd 40, c 50)."""

    kp: np.ndarray = vector_field([2649.0], doc="proportional gain Kp [1/s^2]")
    kd: np.ndarray = vector_field([170.0], doc="derivative gain Kd [1/s]")
    c: float = scalar_field(344.9, doc="observer bandwidth c [1/s]: the estimate error decays as exp(-c t)")


class NdobComputedTorque(ControlLaw):
    """NDOB + computed torque. Signals: ``e``, ``d_hat`` (the disturbance estimate in Nm)."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "ndob_ct"
    title = "NDOB + computed torque"
    equations = "Chen et al. 2000"
    Gains = NdobGains

    def __init__(self, model, gains, ts):
        super().__init__(model, gains, ts)
        self.z: np.ndarray | None = None
        self.held: np.ndarray | None = None   # H - tau - c M q_dot of the last sample

    def reset(self):
        """Uninitialised: the next sample starts the observer at d_hat = 0."""
        super().reset()
        self.z = None
        self.held = None

    def step(self, t, q, qd, ref):
        """z over ``dt``, d_hat = z + c M q_dot, then tau = M (q_d_ddot + Kd e_dot + Kp e) + H - d_hat."""
        g = self.gains
        m, h = self.model.inertia_and_bias(q, qd)
        p = g.c * matvec(m, qd)
        if self.z is None:
            self.z = -p   # d_hat(0) = 0
        elif self.held is not None:
            self.z = self.z + self.dt * (-g.c * self.z + g.c * self.held)
        d_hat = self.z + p
        e, ed = ref.q - q, ref.qd - qd
        tau = matvec(m, ref.qdd + g.kd * ed + g.kp * e) + h - d_hat
        self.held = h - tau - p
        self._signals = {"e": e, "d_hat": d_hat}
        return tau

    def state_arrays(self):
        """The observer state z (kept across a gain change once started)."""
        return {} if self.z is None else {"z": self.z}

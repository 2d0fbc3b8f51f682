"""The synchronous terminal sliding surface shared by the two proposed laws, Eq. 11-18 / 34-36.

    epsilon = T e,  epsilon_dot = T e_dot                                        (Eq. 12)
    S    = e_dot + beta e + alpha [epsilon]^L                                    (Eq. 15)
    tau0 = M(q) q_d_ddot + H(q, q_dot)                                           (Eq. 17 / 35)
    tau1 = M(q) (alpha sat(L |eps|^(L-1) eps_dot) + beta e_dot + K sat(S))       (Eq. 18 / 36)

(errata.md: q_d_ddot in tau0, beta e_dot in tau1.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import ControlLaw, RemarkGains, matvec, power_rate, sig_power, switching, vector_field
from .sync import sync_matrix


@dataclass(frozen=True)
class SyncSurfaceGains(RemarkGains):
    """Section 4.1 values common to PFTC S-TSMC and PFTC NN-S-TSMC."""

    psi: np.ndarray = vector_field([2.0], doc="coupling gains psi (Eq. 11)")
    alpha: np.ndarray = vector_field([0.5], doc="terminal gain alpha (Eq. 15)")
    beta: np.ndarray = vector_field([0.72], doc="linear gain beta (Eq. 15)")
    lam: np.ndarray = vector_field([0.6], rule="unit_open", doc="fractional power Lambda (Eq. 15)")
    k: np.ndarray = vector_field([80.0, 80.0, 110.0], doc="switching gain K (Eq. 18)")


@dataclass(frozen=True)
class SurfaceTerms:
    """One evaluation of the surface; arrays shape (..., n), m shape (..., n, n)."""

    e: np.ndarray
    e_dot: np.ndarray
    eps: np.ndarray
    eps_dot: np.ndarray
    s: np.ndarray
    m: np.ndarray
    tau0: np.ndarray
    tau1: np.ndarray


class SynchronousLaw(ControlLaw):
    """Base of the two proposed laws: evaluates Eq. 12, 15, 17 and 18."""

    def __init__(self, model, gains, ts):
        super().__init__(model, gains, ts)
        self.t_matrix = sync_matrix(gains.psi)

    def surface(self, q: np.ndarray, qd: np.ndarray, ref) -> SurfaceTerms:
        """The terms the two proposed laws share: eps = T e (Eq. 12), S (Eq. 15), tau0 = M q_d_ddot + H and tau1
        = M (alpha sat(lambda |eps|^(lambda-1) eps_dot) + beta e_dot + K sat(S)) (Eq. 17-18, errata.md)."""
        g = self.gains
        m, h = self.model.inertia_and_bias(q, qd)
        e, ed = ref.q - q, ref.qd - qd
        eps, eps_dot = matvec(self.t_matrix, e), matvec(self.t_matrix, ed)
        s = ed + g.beta * e + g.alpha * sig_power(eps, g.lam)
        tau0 = matvec(m, ref.qdd) + h
        accel = g.alpha * power_rate(eps, eps_dot, g.lam, g.u_s) + g.beta * ed + g.k * switching(s, g.delta, g.sat_mode)
        return SurfaceTerms(e, ed, eps, eps_dot, s, m, tau0, matvec(m, accel))

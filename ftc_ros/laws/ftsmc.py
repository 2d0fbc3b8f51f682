"""Conventional fast terminal sliding mode control (FTSMC), paper Eq. 47-48 (baseline [46]).

    S    = e_dot + d e + c [e]^L                                               (Eq. 48)
    tau0 = M(q) (q_d_ddot + d e_dot + c sat(L |e|^(L-1) e_dot)) + H(q, q_dot)   (Eq. 47)
    tau1 = M(q) K1 sat(S)                                                      (Eq. 47, Remark 2)
    tau  = tau0 + tau1

[e]^L and |e|^(L-1) replace the printed e^L, e^(L-1) (errata.md: e < 0 here).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import ControlLaw, RemarkGains, matvec, power_rate, sig_power, switching, vector_field


@dataclass(frozen=True)
class FtsmcGains(RemarkGains):
    """Section 4.1 values for the conventional FTSMC."""

    c: np.ndarray = vector_field([0.5], doc="terminal gain c (Eq. 48)")
    d: np.ndarray = vector_field([0.72], doc="linear gain d (Eq. 48)")
    lam: np.ndarray = vector_field([0.6], rule="unit_open", doc="fractional power Lambda (Eq. 48)")
    k1: np.ndarray = vector_field([80.0, 80.0, 110.0], doc="switching gain K1 (Eq. 47)")


class Ftsmc(ControlLaw):
    """Conventional FTSMC. Signals: ``e``, ``S`` (shape (n,))."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "ftsmc"
    equations = "Eq. 47-48"
    Gains = FtsmcGains

    def step(self, t, q, qd, ref):
        """Eq. 47-48: S = e_dot + D e + C [e]^lambda; tau = M (q_d_ddot + D e_dot + C sat(lambda |e|^(lambda-1)
        e_dot) + K1 sat(S)) + H."""
        g = self.gains
        m, h = self.model.inertia_and_bias(q, qd)
        e, ed = ref.q - q, ref.qd - qd
        s = ed + g.d * e + g.c * sig_power(e, g.lam)
        accel = ref.qdd + g.d * ed + g.c * power_rate(e, ed, g.lam, g.u_s) + g.k1 * switching(s, g.delta, g.sat_mode)
        self._signals = {"e": e, "S": s}
        return matvec(m, accel) + h

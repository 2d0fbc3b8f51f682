"""Proposed robust passive FTC with synchronous TSMC (PFTC S-TSMC), paper Eq. 15-20.

    tau  = tau0 + tau1 + tau2                                                     (Eq. 16)
    tau2 = w S / ||S||  (0 when S = 0),
    w    = (a0 + a1 ||q|| + a2 ||q_dot||^2 + gamma ||tau0 + tau1||) / (1 - gamma)   (Eq. 19)

gamma = 0.2 is taken from Section 4.1, not from Eq. 20 (errata.md). tau0, tau1 and S are the
synchronous surface terms of :mod:`ftc_ros.laws.synchronous`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import dot, norm, scalar_field
from .synchronous import SynchronousLaw, SyncSurfaceGains


@dataclass(frozen=True)
class PftcStsmcGains(SyncSurfaceGains):
    """Section 4.1 robust-term values (Eq. 19)."""

    gamma: float = scalar_field(0.2, rule="unit_halfopen", doc="gamma of Eq. 19-20, in [0, 1)")
    a0: float = scalar_field(5.0, rule="nonnegative", doc="a0 of Assumption 1 / Eq. 19")
    a1: float = scalar_field(20.0, rule="nonnegative", doc="a1 of Assumption 1 / Eq. 19")
    a2: float = scalar_field(5.0, rule="nonnegative", doc="a2 of Assumption 1 / Eq. 19")


class PftcStsmc(SynchronousLaw):
    """PFTC S-TSMC. Signals: ``e``, ``eps`` (synchronization error), ``S``, ``tau2``."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "pftc_stsmc"
    equations = "Eq. 11-20"
    Gains = PftcStsmcGains

    def step(self, t, q, qd, ref):
        """Eq. 16-19: tau = tau0 + tau1 + tau2, tau2 = S w / ||S|| with w = (a0 + a1 ||q|| + a2 ||q_dot||^2 +
        gamma ||tau0 + tau1||) / (1 - gamma) (0 at S = 0)."""
        g = self.gains
        st = self.surface(q, qd, ref)
        nominal = st.tau0 + st.tau1
        norm_s = norm(st.s)[..., None]   # per run of a batch: shape (..., 1)
        bound = g.a0 + g.a1 * norm(q) + g.a2 * dot(qd, qd) + g.gamma * norm(nominal)
        w = (bound / (1.0 - g.gamma))[..., None]
        tau2 = self.relay(st.s, norm_s, w)
        self._signals = {"e": st.e, "eps": st.eps, "S": st.s, "tau2": tau2}
        return nominal + tau2

    def relay(self, s: np.ndarray, norm_s: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Eq. 19's unit-vector relay tau2 = w S / ||S|| (0 at S = 0), as printed."""
        moving = norm_s > 0.0   # S = 0: tau2 = 0 (the division is by 1 there, and thrown away)
        return np.where(moving, s * (w / np.where(moving, norm_s, 1.0)), 0.0)


@dataclass(frozen=True)
class PftcBoundaryGains(PftcStsmcGains):
    """Eq. 19's gains and the boundary layer's width."""

    phi: float = scalar_field(0.8, rule="positive", doc="boundary layer of the relay: tau2 = w S / max(||S||, phi); "
                                                        "0.8: Remark 2's own bound for sign(S)")


class PftcStsmcBoundary(PftcStsmc):
    """PFTC S-TSMC with Eq. 19's relay inside a boundary layer (not the paper's printed law; the paper
    says chattering was mitigated with saturation, Remark 2, without saying how for tau2): tau2 =
    w S / max(||S||, phi), the unit-vector relay outside ||S|| >= phi and a linear gain w / phi inside
    (Slotine and Li, *Applied Nonlinear Control*, 1991, Sec. 7.3). Reported beside the literal law."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "pftc_stsmc_bl"
    base_law = "pftc_stsmc"
    title = "PFTC S-TSMC, boundary-layer relay"
    equations = "Eq. 11-20 + a boundary layer on Eq. 19 (Slotine and Li 1991)"
    Gains = PftcBoundaryGains

    def relay(self, s, norm_s, w):
        """tau2 = w S / max(||S||, phi)."""
        return s * (w / np.maximum(norm_s, self.gains.phi))

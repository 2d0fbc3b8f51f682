"""Proposed passive FTC with synchronous TSMC and a Chebyshev ONN (PFTC NN-S-TSMC), Eq. 27-37.

    X_i = [eps_i, eps_dot_i]                                  (Eq. 28, one ONN per joint)
    zeta_hat_i = W_i^T Psi_i(X_i)                             (Eq. 27, 32)
    tau = tau0 + tau1 + tau2,  tau2 = zeta_hat                (Eq. 34-37)
    dW_i/dt = (1/eta) Psi_i (M^-1 S)_i                        (Eq. 33, corrected; errata.md)

The printed update dW/dt = -eta S^T M^-1 Psi does not cancel the cross term of V_dot for
V = S^T S / 2 + eta tr(W~^T W~) / 2 (Eq. 38, 43): with W~ = W - W_hat that needs the sign +
and the gain 1/eta. It is discretised by explicit Euler: at the start of each step the weights
advance over the time since the previous sample (``dt``) at the rate of that sample; the torque
is then computed with them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import scalar_field, solve
from .chebyshev import ChebyshevNetwork
from .synchronous import SynchronousLaw, SyncSurfaceGains


@dataclass(frozen=True)
class NnStsmcGains(SyncSurfaceGains):
    """Section 4.1 learning rate and the network's shape (errata.md)."""

    eta: float = scalar_field(0.01, doc="learning rate eta of Eq. 33 (the update gain is 1/eta)")
    order: float = scalar_field(3, rule="order", doc="highest Chebyshev order per input (3: T0..T3)")
    bound_eps: float = scalar_field(0.05, doc="normalisation bound b of eps (Eq. 29, a = -b)")
    bound_eps_dot: float = scalar_field(0.5, doc="normalisation bound b of eps_dot (Eq. 29, a = -b)")


class NnStsmc(SynchronousLaw):
    """PFTC NN-S-TSMC. Signals: ``e``, ``eps``, ``S``, ``zeta_hat`` (n,), ``weights`` (n, 16)."""

    name = "nn_stsmc"
    equations = "Eq. 27-37"
    Gains = NnStsmcGains

    def __init__(self, model, gains, ts):
        super().__init__(model, gains, ts)
        self.network = ChebyshevNetwork(self.n, int(gains.order), gains.bound_eps, gains.bound_eps_dot)
        self.held: tuple[np.ndarray, np.ndarray] | None = None   # (M^-1 S, Psi) of the last step

    def reset(self):
        """W = 0 (Eq. 33's initial weights), no held update."""
        super().reset()
        self.network.reset()
        self.held = None

    def step(self, t, q, qd, ref):
        """Eq. 33 over ``dt`` with the last sample's rate, then tau = tau0 + tau1 + W^T Psi (Eq. 34-37)."""
        if self.held is not None:   # Eq. 33 over the time since the last sample
            m_inv_s, basis_held = self.held
            self.network.weights += (self.dt / self.gains.eta) * m_inv_s[:, None] * basis_held
        st = self.surface(q, qd, ref)
        basis = self.network.basis(st.eps, st.eps_dot)
        zeta_hat = self.network.output(basis)
        self._signals = {"e": st.e, "eps": st.eps, "S": st.s, "zeta_hat": zeta_hat,
                         "weights": self.network.weights.copy()}
        self.held = (solve(st.m, st.s), basis)
        return st.tau0 + st.tau1 + zeta_hat

    def state_arrays(self):
        """The weights (kept across a gain change)."""
        return {"weights": self.network.weights}

    def take_state_from(self, other):
        """Continue the weights and the held update of ``other`` (a gain change) when the network's shape is kept."""
        super().take_state_from(other)
        held = getattr(other, "held", None)
        if held is not None and held[1].shape == self.network.weights.shape:
            self.held = held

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

from ..arm.linalg import solve
from .base import scalar_field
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

    batchable = True   # written on (..., n) arrays: test/test_batch.py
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
        self.network.reset(self.batch)
        self.held = None

    def step(self, t, q, qd, ref):
        """Eq. 33 over ``dt`` with the last sample's rate, then tau = tau0 + tau1 + W^T Psi (Eq. 34-37)."""
        if self.held is not None:   # Eq. 33 over the time since the last sample
            self.learn(*self.held)
        st = self.surface(q, qd, ref)
        basis = self.network.basis(st.eps, self.network_rate(st.eps_dot))
        zeta_hat = self.network.output(basis)
        self._signals = {"e": st.e, "eps": st.eps, "S": st.s, "zeta_hat": zeta_hat,
                         "weights": self.network.weights.copy()}
        self.held = (solve(st.m, st.s), basis)
        return st.tau0 + st.tau1 + zeta_hat

    def learn(self, m_inv_s: np.ndarray, basis: np.ndarray) -> None:
        """Eq. 33 over ``dt``: W += dt / eta (M^-1 S) Psi (the corrected sign and gain of errata.md)."""
        self.network.weights += (self.dt / self.gains.eta) * m_inv_s[..., None] * basis

    def network_rate(self, eps_dot: np.ndarray) -> np.ndarray:
        """The network's second input (Eq. 28): eps_dot itself in the paper's law."""
        return eps_dot

    def state_arrays(self):
        """The weights (kept across a gain change)."""
        return {"weights": self.network.weights}

    def take_state_from(self, other):
        """Continue the weights and the held update of ``other`` (a gain change) when the network's shape is kept."""
        super().take_state_from(other)
        held = getattr(other, "held", None)
        if held is not None and held[1].shape == self.network.weights.shape:
            self.held = held


@dataclass(frozen=True)
class NnRobustGains(NnStsmcGains):
    """NN-S-TSMC's gains and the three robustifications' own."""

    leakage: float = scalar_field(0.05, rule="nonnegative", doc="sigma of the leakage: dW/dt gains -sigma W / eta "
                                                                "(0: none)")
    dead_zone: float = scalar_field(0.002, rule="nonnegative", doc="no learning while max |S| is below this (0: "
                                                                   "none)")
    rate_filter: float = scalar_field(0.005, rule="nonnegative", doc="time constant of the low-pass filter on the "
                                                                     "network's eps_dot input [s] (0: none)")


class NnStsmcRobust(NnStsmc):
    """PFTC NN-S-TSMC with a robust adaptive law (not the paper's law; robustified for the
    ``encoder_noise_1e-3`` and ``state_delay_2ms`` scenarios of the benchmark, where the paper's law
    diverges).

    With noise, S never rests at zero and Eq. 33 integrates the noise into W without bound (the
    weights drift); the network's eps_dot input is the noisiest signal of all. This variant adds the
    two classic fixes of robust adaptive control (P. A. Ioannou and J. Sun, *Robust Adaptive Control*,
    Prentice Hall 1996, Ch. 8): sigma-modification (leakage, dW/dt = (1/eta)(Psi (M^-1 S) - sigma W))
    and a dead zone (no learning while max |S| < ``dead_zone``), and filters the network's eps_dot
    input with a first-order low-pass of time constant ``rate_filter``. With all three at 0 it is
    the paper's law.
    """

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "nn_stsmc_robust"
    base_law = "nn_stsmc"
    title = "NN-S-TSMC, robust adaptation"
    equations = "Eq. 27-37 + leakage and dead zone (Ioannou and Sun 1996)"
    Gains = NnRobustGains

    def __init__(self, model, gains, ts):
        super().__init__(model, gains, ts)
        self.filtered: np.ndarray | None = None
        self._held_s = self.zeros(self.n)   # S of the last sample (the dead zone's test)

    def reset(self):
        """The paper's reset, and the filter empty."""
        super().reset()
        self.filtered = None
        self._held_s = self.zeros(self.n)

    def learn(self, m_inv_s, basis):
        """Eq. 33 with leakage, nothing inside the dead zone (``max |S|`` there: ``|M^-1 S|`` scaled by
        M is S itself, so the held S decides)."""
        g = self.gains
        learning = np.max(np.abs(self._held_s), axis=-1)[..., None, None] >= g.dead_zone   # dead_zone 0: always
        np.add(self.network.weights, (self.dt / g.eta) * m_inv_s[..., None] * basis, out=self.network.weights,
               where=learning)
        if g.leakage > 0.0:
            self.network.weights -= (self.dt / g.eta) * g.leakage * self.network.weights

    def network_rate(self, eps_dot):
        """eps_dot through a first-order low-pass (over ``dt``; the first sample passes as it is)."""
        tc = self.gains.rate_filter
        if tc <= 0.0 or self.filtered is None:
            self.filtered = eps_dot.copy()
        else:
            self.filtered = self.filtered + self.dt / (tc + self.dt) * (eps_dot - self.filtered)
        return self.filtered

    def step(self, t, q, qd, ref):
        """The paper's step with the robust learning and the filtered input."""
        tau = super().step(t, q, qd, ref)
        self._held_s = self._signals["S"]
        return tau

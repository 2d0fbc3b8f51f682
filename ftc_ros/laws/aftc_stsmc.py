"""Active FTC with synchronous TSMC and an extended state observer (AFTC S-TSMC), Eq. 49-52.

    E     = alpha e + beta int [eps]^L dt                                   (Eq. 49)
    E_dot = alpha e_dot + beta [eps]^L
    S     = E_dot + Gamma [E]^L                                             (Eq. 50)
    tau_eq = M (q_d_ddot + alpha^-1 beta sat(L|eps|^(L-1) eps_dot)
                + alpha^-1 Gamma sat(L|E|^(L-1) E_dot)) + H                 (Eq. 51, errata.md)
    tau_0  = M K1 sat(S),   tau_ob = -M phi_hat                             (Eq. 51)

phi_hat comes from the extended state observer of Eq. 52 (:mod:`ftc_ros.laws.eso`), fed with the
commanded torque. The integral and the observer advance at the start of each step over the time
since the previous sample (``dt``) with that sample's inputs held: explicit Euler for the integral,
the observer's exact zero-order hold for the period (:mod:`ftc_ros.laws.eso`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..arm.linalg import solve
from .base import ControlLaw, RemarkGains, matvec, power_rate, scalar_field, sig_power, switching, vector_field
from .eso import ExtendedStateObserver
from .sync import sync_matrix


@dataclass(frozen=True)
class AftcStsmcGains(RemarkGains):
    """Section 4.1 values for AFTC S-TSMC; observer gains from errata.md (the paper gives none)."""

    psi: np.ndarray = vector_field([2.0], doc="coupling gains psi (Eq. 11)")
    alpha: np.ndarray = vector_field([1.0], doc="coupling gain alpha (Eq. 49)")
    beta: np.ndarray = vector_field([0.5], doc="integral coupling gain beta (Eq. 49)")
    lam: np.ndarray = vector_field([0.6], rule="unit_open", doc="fractional power Lambda")
    gamma: np.ndarray = vector_field([7.0], doc="surface gain Gamma (Eq. 50)")
    k1: np.ndarray = vector_field([80.0, 80.0, 110.0], doc="switching gain K1 (Eq. 51)")
    eso_a1: float = scalar_field(3.0, doc="observer gain alpha1 (Eq. 52)")
    eso_a2: float = scalar_field(3.0, doc="observer gain alpha2 (Eq. 52)")
    eso_a3: float = scalar_field(1.0, doc="observer gain alpha3 (Eq. 52)")
    eso_eps: float = scalar_field(0.01, rule="unit_open", scale=True,
                                  doc="observer epsilon (Eq. 52); poles at -1/eps")
    e_floor: float = scalar_field(0.0, rule="nonnegative",
                                  doc="not in the paper (0 = the paper's law): |E| in the Remark 1 term of Eq. 51 "
                                      "is taken no smaller than this, bounding its gain (the sensitivity study of "
                                      "docs/reproduction.md)")
    eps_floor: float = scalar_field(0.0, rule="nonnegative",
                                    doc="not in the paper (0 = the paper's law): the same for |eps| in the other "
                                        "Remark 1 term of Eq. 51")


class AftcStsmc(ControlLaw):
    """AFTC S-TSMC. Signals: ``e``, ``eps``, ``E``, ``S``, ``phi_hat``, ``d_hat`` = M phi_hat (shape (n,))."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "aftc_stsmc"
    equations = "Eq. 49-52"
    Gains = AftcStsmcGains

    def __init__(self, model, gains, ts):
        super().__init__(model, gains, ts)
        self.t_matrix = sync_matrix(gains.psi)
        self.observer = ExtendedStateObserver(self.n, ts, gains.eso_a1, gains.eso_a2, gains.eso_a3, gains.eso_eps)
        self.integral = self.zeros(self.n)
        self.held: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None   # (eps_pow, q, f_hat) of the last step

    def reset(self):
        """The observer uninitialised (it starts from the next state), the integral and the held inputs cleared."""
        super().reset()
        self.observer.reset(self.batch)
        self.integral = self.zeros(self.n)
        self.held = None

    def step(self, t, q, qd, ref):
        """The integral of Eq. 49 and the observer of Eq. 52 over ``dt`` with the last sample's inputs, then tau
        of Eq. 51 with phi_hat."""
        g = self.gains
        if not self.observer.initialised:
            self.observer.start(q, qd)
        elif self.held is not None:   # the time since the last sample, under its inputs
            eps_pow_held, q_held, f_hat_held = self.held
            self.integral = self.integral + self.dt * eps_pow_held
            self.observer.update(q_held, f_hat_held, self.dt)
        m, h = self.model.inertia_and_bias(q, qd)
        e, ed = ref.q - q, ref.qd - qd
        eps, eps_dot = matvec(self.t_matrix, e), matvec(self.t_matrix, ed)
        eps_pow = sig_power(eps, g.lam)
        big_e = g.alpha * e + g.beta * self.integral
        big_e_dot = g.alpha * ed + g.beta * eps_pow
        s = big_e_dot + g.gamma * sig_power(big_e, g.lam)
        phi_hat = self.observer.phi_hat.copy()
        accel = (ref.qdd + g.beta / g.alpha * power_rate(eps, eps_dot, g.lam, g.u_s, g.eps_floor)
                 + g.gamma / g.alpha * power_rate(big_e, big_e_dot, g.lam, g.u_s, g.e_floor)
                 + g.k1 * switching(s, g.delta, g.sat_mode) - phi_hat)
        tau, integrate = self.limited(matvec(m, accel) + h)
        self._signals = {"e": e, "eps": eps, "E": big_e, "S": s, "phi_hat": phi_hat,
                         "d_hat": matvec(m, phi_hat)}   # the disturbance in torque: the residual of fault detection
        f_hat = solve(m, tau - self.model.bias(q, self.observer.x2_hat))
        self.held = (np.where(integrate, eps_pow, 0.0), q.copy(), f_hat)
        return tau

    def limited(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray | bool]:
        """The torque sent and fed to the observer, and whether Eq. 49's integral runs on (per run of a
        batch: shape (..., 1)): the paper's law sends what it computes and always integrates (a variant
        limits it: AftcStsmcAntiWindup)."""
        return tau, True

    def state_arrays(self):
        """The integral and the observer's state (kept across a gain change)."""
        return {"integral": self.integral, "observer": self.observer.z}

    def take_state_from(self, other):
        """Continue the observer, the integral and the held inputs of ``other`` (a gain change)."""
        super().take_state_from(other)
        self.observer.initialised = getattr(getattr(other, "observer", None), "initialised", False)
        self.held = getattr(other, "held", None)


@dataclass(frozen=True)
class AftcAntiWindupGains(AftcStsmcGains):
    """AFTC S-TSMC's gains and the actuator limits the controller is told."""

    torque_limit: np.ndarray = vector_field([1.0e9], doc="the actuators' limit per joint [Nm]: the command is "
                                                         "clipped to it and the observer fed the clipped torque; "
                                                         "1e9: no limit (the paper's law)", tuned=False)


class AftcStsmcAntiWindup(AftcStsmc):
    """AFTC S-TSMC with anti-windup (not the paper's law; robustified for the ``tx60l_limits``
    scenario of the benchmark, where the actuators saturate).

    Eq. 52's observer is fed f_hat = M^-1 (tau - H) with the torque the law computed; when the
    actuators deliver less, the observer reads the shortfall as a disturbance, phi_hat grows, the law
    asks for still more torque: windup. This variant (1) clips its command at ``torque_limit`` and
    feeds the observer the clipped torque (what the actuators deliver, as far as the controller can
    know it), and (2) holds Eq. 49's integral while any joint is clipped (conditional integration,
    K. J. Astrom and L. Rundqwist, "Integrator windup and how to avoid it", ACC 1989). With the
    default limit (1e9 Nm) it is the paper's law, bit for bit.
    """

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "aftc_stsmc_aw"
    base_law = "aftc_stsmc"
    title = "AFTC S-TSMC, anti-windup"
    equations = "Eq. 49-52 + conditional integration (Astrom and Rundqwist 1989)"
    Gains = AftcAntiWindupGains

    def limited(self, tau):
        """tau clipped at ``torque_limit``; the integral held while any joint is clipped."""
        limit = self.gains.torque_limit
        clipped = np.minimum(np.maximum(tau, -limit), limit)
        return clipped, ~np.any(clipped != tau, axis=-1, keepdims=True)

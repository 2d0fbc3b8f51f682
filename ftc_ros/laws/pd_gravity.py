"""Baseline from outside the paper: PD control with gravity compensation.

    tau = Kp e + Kd e_dot + G(q)

Source: M. Takegaki and S. Arimoto, "A new feedback method for dynamic control of manipulators",
*ASME J. Dynamic Systems, Measurement, and Control* 103(2), 1981, pp. 119-125 (PD plus gravity is
globally asymptotically stable for a constant set point; for a moving reference, as here, it lags
by what the inertia and Coriolis terms demand). No model beyond G(q), no robust term: the floor
a fault-tolerant law has to beat.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import ControlLaw, vector_field


#: Defaults: the tuner's on the paper's scenario (`ftc-ros tune --law pd_gravity --trials 12 --duration 8`,
#: started from the textbook values of the docstring), rounded to 4 digits.
@dataclass(frozen=True)
class PdGravityGains:
    """Joint-space stiffness and damping (torque per rad and per rad/s; the tuner started from 2000, 100)."""

    kp: np.ndarray = vector_field([19530.0], doc="proportional gain Kp [Nm/rad]")
    kd: np.ndarray = vector_field([185.0], doc="derivative gain Kd [Nm s/rad]")


class PdGravity(ControlLaw):
    """PD + gravity compensation. Signals: ``e`` (shape (n,))."""

    batchable = True   # written on (..., n) arrays: test/test_batch.py
    name = "pd_gravity"
    title = "PD + gravity"
    equations = "Takegaki and Arimoto 1981"
    Gains = PdGravityGains

    def step(self, t, q, qd, ref):
        """tau = Kp e + Kd e_dot + G(q)."""
        g = self.gains
        e, ed = ref.q - q, ref.qd - qd
        self._signals = {"e": e}
        return g.kp * e + g.kd * ed + self.model.gravity(q)

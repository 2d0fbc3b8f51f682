"""Switching the active law at run time without a torque jump (bumpless-style blend).

A new law starts from its reset state at the current sample (the observer from the current
q, q_dot; NN weights and integrals at zero). For ``blend_time`` seconds both laws are stepped
and the torque is blended linearly from the old to the new one, so the actuators do not see
the jump of whatever the old law had learned or estimated (ros2_control switches abruptly; this
is an option on top). ``blend_time = 0`` switches at the next sample.
"""

from __future__ import annotations

import numpy as np

from .base import ControlLaw


class LawSwitcher:
    """Holds the active law and, during a switch, the outgoing one."""

    def __init__(self, law: ControlLaw, blend_time: float = 0.0):
        self.active = law
        self.outgoing: ControlLaw | None = None
        self.blend_time = blend_time
        self.blend_start: float | None = None

    def switch_to(self, law: ControlLaw) -> None:
        """Make ``law`` active from the next step on, blending over ``blend_time``."""
        law.reset()
        if self.blend_time > 0.0:
            self.outgoing, self.blend_start = self.active, None
        else:
            self.outgoing = None
        self.active = law

    def step(self, t: float, q: np.ndarray, qd: np.ndarray, ref) -> np.ndarray:
        tau = self.active.step(t, q, qd, ref)
        if self.outgoing is None:
            return tau
        if self.blend_start is None:
            self.blend_start = t
        weight = (t - self.blend_start) / self.blend_time
        if weight >= 1.0:
            self.outgoing = None
            return tau
        return weight * tau + (1.0 - weight) * self.outgoing.step(t, q, qd, ref)

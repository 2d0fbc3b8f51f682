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

    def step(self, t: float, q: np.ndarray, qd: np.ndarray, ref, period: float | None = None) -> np.ndarray:
        """The torque for the sample at ``t``, ``period`` seconds after the previous one (None: the
        control period): the active law's, blended with the outgoing law's during a switch."""
        tau = self.active.step_over(self.active.ts if period is None else period, t, q, qd, ref)
        if self.outgoing is None:
            return tau
        if self.blend_start is None:
            self.blend_start = t
        weight = (t - self.blend_start) / self.blend_time
        if weight >= 1.0:
            self.outgoing = None
            return tau
        old = self.outgoing.step_over(self.outgoing.ts if period is None else period, t, q, qd, ref)
        return weight * tau + (1.0 - weight) * old

    def update_gains(self, law: ControlLaw) -> None:
        """The active law with new gains, keeping its state (observer, weights, integrals)."""
        law.take_state_from(self.active)
        self.active = law

    def abort(self) -> None:
        """Drop a blend in progress and reset the active law (after a refused output)."""
        self.outgoing = None
        self.active.reset()

    def apply(self, flat: dict, names: set[str], build) -> str | None:
        """A change of /controller parameters (``flat``: all values after it, ``names``: what changed)
        on the running law, as the controller node and ``simulate`` both do it: a new ``control_law``
        is switched to (blended); a gain of the active law rebuilds it keeping its state; ``build(name,
        flat)`` makes a law. Returns ``"switch"``, ``"gains"`` or None (nothing to do for the law)."""
        self.blend_time = float(flat["switch_blend_time"])
        target, active = flat["control_law"], self.active.name
        if target == active and not any(n.startswith(active + ".") for n in names):
            return None
        law = build(target, flat)
        if law.name == active:
            self.update_gains(law)
            return "gains"
        self.switch_to(law)
        return "switch"

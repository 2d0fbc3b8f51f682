"""Encoder faults and noise: the joint state as the controller sees it (no ROS).

Per joint (``sensor.joint``: a URDF name, a 1-based number, or ``all``), from ``sensor.onset``
on (the noise from t = 0, as a real encoder's): Gaussian noise of ``sensor.noise_sd`` rad on q
(and ``sensor.velocity_noise_sd`` rad/s on q_dot), a bias of ``sensor.bias`` rad, a drift of
``sensor.drift`` rad/s, stuck-at (``sensor.stuck``: the value at the onset, frozen) and dropout
(``sensor.dropout``: the probability that a sample does not arrive, so the controller keeps the
last one it had). The draws of sample k come from a generator seeded with (``sensor.seed``, k):
the same in ``ftc-ros simulate`` and over ROS in lockstep, and independent of everything else.
The plant's true state is kept apart: the metrics use the truth.

Velocity (``sensor.velocity``): ``measured`` (the true q_dot, with its own noise: a tachometer or
the drive's estimate) or ``differentiated`` (not in the paper): the backward difference of the
reported positions over the control period, (q_k - q_{k-1}) / Ts, as a controller that reads only an
encoder computes it; with ``sensor.resolution`` (rad per count, 0: none) the positions are quantised
first. A 1e-4 rad noise then becomes about sqrt(2) 1e-4 / Ts = 0.14 rad/s of velocity noise at 1 kHz.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..rules import (
    Param,
    ParamError,
    Rule,
    boolean,
    check,
    choice,
    integer_at_least,
    nonnegative,
    number,
    probability,
    rules_of,
)
from .faults import joint_index

KEYS = ("enabled", "joint", "onset", "noise_sd", "velocity_noise_sd", "bias", "drift", "stuck", "dropout", "seed",
        "velocity", "resolution")
VELOCITY_MODELS = ("measured", "differentiated")
_JOINT = Rule("a joint name, its 1-based number, or all",
              lambda x: isinstance(x, (str, int)) and not isinstance(x, bool), "the joints the encoder model acts on")
#: ``sensor.*`` of /plant, declared here with the model they configure (folded into the plant's schema).
PARAMS: dict[str, Param] = {
    "sensor.enabled": Param(False, boolean("encoder faults and noise on /joint_states as the controller sees it (the "
                                           "truth on /plant/true_joint_states)")),
    "sensor.joint": Param("all", _JOINT),
    "sensor.onset": Param(0.0, number("time from which bias, drift and stuck-at act (noise: always)", "s")),
    "sensor.noise_sd": Param(0.0, nonnegative("Gaussian noise on q", "rad")),
    "sensor.velocity_noise_sd": Param(0.0, nonnegative("Gaussian noise on q_dot", "rad/s")),
    "sensor.bias": Param(0.0, number("constant offset of q", "rad")),
    "sensor.drift": Param(0.0, number("offset of q growing from the onset", "rad/s")),
    "sensor.stuck": Param(False, boolean("from the onset, q frozen at its value then (q_dot 0)")),
    "sensor.dropout": Param(0.0, probability("a sample lost: the controller keeps the last one")),
    "sensor.seed": Param(0, integer_at_least(0, "seed of the draws (sample k: generator (seed, k))")),
    "sensor.velocity": Param("measured", choice(VELOCITY_MODELS, "measured: q_dot as the plant has it, with "
                                                "velocity_noise_sd; differentiated: (q_k - q_k-1) / control_period "
                                                "of the reported positions (an encoder alone)")),
    "sensor.resolution": Param(0.0, nonnegative("encoder resolution: the positions quantised to this step "
                                                "(0: not quantised)", "rad")),
}
DEFAULTS = {name: p.default for name, p in PARAMS.items()}


@dataclass
class SensorModel:
    """What the encoders report for a true (q, q_dot) at sample k (time t)."""

    mask: np.ndarray          # (n,) bool: the joints it applies to
    onset: float
    noise_sd: float = 0.0
    velocity_noise_sd: float = 0.0
    bias: float = 0.0
    drift: float = 0.0
    stuck: bool = False
    dropout: float = 0.0
    seed: int = 0
    velocity: str = "measured"
    resolution: float = 0.0
    period: float = 0.001   # the control period: the differentiated velocity's step

    def __post_init__(self):
        self.reset()

    def reset(self) -> None:
        """Nothing frozen, no last sample: a new run."""
        self.frozen: tuple[np.ndarray, np.ndarray] | None = None
        self.last: tuple[np.ndarray, np.ndarray] | None = None
        self.previous_q: np.ndarray | None = None   # differentiated: the last sample's reported positions

    def measure(self, k: int, t: float, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q, q_dot) as measured at sample k; call once per sample, in order."""
        rng = np.random.default_rng([self.seed, k])
        n = q.size
        noise_q, noise_qd, lost = rng.standard_normal(n), rng.standard_normal(n), rng.random()
        mq, mqd = q.copy(), qd.copy()
        m = self.mask
        if self.noise_sd:
            mq[m] += self.noise_sd * noise_q[m]
        if self.velocity_noise_sd:
            mqd[m] += self.velocity_noise_sd * noise_qd[m]
        if self.resolution:
            mq[m] = np.round(mq[m] / self.resolution) * self.resolution
        if t >= self.onset:
            mq[m] += self.bias + self.drift * (t - self.onset)
            mqd[m] += self.drift
            if self.stuck:
                if self.frozen is None:
                    self.frozen = (mq.copy(), np.zeros(n))
                mq[m], mqd[m] = self.frozen[0][m], self.frozen[1][m]
        if self.velocity == "differentiated":
            previous = mq if self.previous_q is None else self.previous_q
            mqd[m] = (mq[m] - previous[m]) / self.period
            self.previous_q = mq.copy()
        if self.last is not None and lost < self.dropout:
            mq[m], mqd[m] = self.last[0][m], self.last[1][m]   # this sample did not arrive: the last one stays
        self.last = (mq.copy(), mqd.copy())
        return mq, mqd


def sensor_from_params(flat: dict[str, Any], joint_names: list[str]) -> SensorModel | None:
    """The model of ``sensor.*`` (None when ``sensor.enabled`` is false); a bad value raises with a
    reason, switched on or not (so that a refused value never waits to be found)."""
    given = {name: flat.get(name, p.default) for name, p in PARAMS.items()}
    check(rules_of(PARAMS), given)
    p = {name.removeprefix("sensor."): value for name, value in given.items()}
    mask = np.zeros(len(joint_names), bool)
    if p["joint"] == "all":
        mask[:] = True
    else:
        try:
            mask[joint_index(p["joint"], joint_names)] = True
        except ValueError:
            raise ParamError("sensor.joint", p["joint"],
                             f"a joint of {joint_names}, its 1-based number, or all") from None
    if not p["enabled"]:
        return None
    return SensorModel(mask, float(p["onset"]), float(p["noise_sd"]), float(p["velocity_noise_sd"]),
                       float(p["bias"]), float(p["drift"]), bool(p["stuck"]), float(p["dropout"]), int(p["seed"]),
                       str(p["velocity"]), float(p["resolution"]),
                       **({"period": float(flat["control_period"])} if p["velocity"] == "differentiated" else {}))

"""Encoder faults and noise: the joint state as the controller sees it (no ROS).

Per joint (``sensor.joint``: a URDF name, a 1-based number, or ``all``), from ``sensor.onset``
on (the noise from t = 0, as a real encoder's): Gaussian noise of ``sensor.noise_sd`` rad on q
(and ``sensor.velocity_noise_sd`` rad/s on q_dot), a bias of ``sensor.bias`` rad, a drift of
``sensor.drift`` rad/s, stuck-at (``sensor.stuck``: the value at the onset, frozen) and dropout
(``sensor.dropout``: the probability that a sample does not arrive, so the controller keeps the
last one it had). The draws of sample k come from a generator seeded with (``sensor.seed``, k):
the same in ``ftc-ros simulate`` and over ROS in lockstep, and independent of everything else.
The plant's true state is kept apart: the metrics use the truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .faults import joint_index

KEYS = ("enabled", "joint", "onset", "noise_sd", "velocity_noise_sd", "bias", "drift", "stuck", "dropout", "seed")
DEFAULTS = {"sensor.enabled": False, "sensor.joint": "all", "sensor.onset": 0.0, "sensor.noise_sd": 0.0,
            "sensor.velocity_noise_sd": 0.0, "sensor.bias": 0.0, "sensor.drift": 0.0, "sensor.stuck": False,
            "sensor.dropout": 0.0, "sensor.seed": 0}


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

    def __post_init__(self):
        self.reset()

    def reset(self) -> None:
        self.frozen: tuple[np.ndarray, np.ndarray] | None = None
        self.last: tuple[np.ndarray, np.ndarray] | None = None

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
        if t >= self.onset:
            mq[m] += self.bias + self.drift * (t - self.onset)
            mqd[m] += self.drift
            if self.stuck:
                if self.frozen is None:
                    self.frozen = (mq.copy(), np.zeros(n))
                mq[m], mqd[m] = self.frozen[0][m], self.frozen[1][m]
        if self.last is not None and lost < self.dropout:
            mq[m], mqd[m] = self.last[0][m], self.last[1][m]   # this sample did not arrive: the last one stays
        self.last = (mq.copy(), mqd.copy())
        return mq, mqd


def sensor_from_params(flat: dict[str, Any], joint_names: list[str]) -> SensorModel | None:
    """The model of ``sensor.*`` (None when ``sensor.enabled`` is false); a bad value raises with a
    reason, switched on or not (so that a refused value never waits to be found)."""
    p = {k: flat.get(f"sensor.{k}", DEFAULTS[f"sensor.{k}"]) for k in KEYS}
    for key in ("onset", "noise_sd", "velocity_noise_sd", "bias", "drift", "dropout"):
        v = p[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"parameter sensor.{key} = {v!r} is not allowed: it must be a finite number")
    for key in ("noise_sd", "velocity_noise_sd"):
        if p[key] < 0:
            raise ValueError(f"parameter sensor.{key} = {p[key]!r} is not allowed: a standard deviation is >= 0")
    if not 0.0 <= p["dropout"] <= 1.0:
        raise ValueError(f"parameter sensor.dropout = {p['dropout']!r} is not allowed: a probability in [0, 1]")
    mask = np.zeros(len(joint_names), bool)
    if p["joint"] == "all":
        mask[:] = True
    else:
        try:
            mask[joint_index(p["joint"], joint_names)] = True
        except ValueError:
            raise ValueError(f"parameter sensor.joint = {p['joint']!r} is not allowed: a joint of {joint_names}, "
                             "its 1-based number, or all") from None
    if isinstance(p["seed"], bool) or not isinstance(p["seed"], int) or p["seed"] < 0:
        raise ValueError(f"parameter sensor.seed = {p['seed']!r} is not allowed: an integer >= 0")
    if not p["enabled"]:
        return None
    return SensorModel(mask, float(p["onset"]), float(p["noise_sd"]), float(p["velocity_noise_sd"]),
                       float(p["bias"]), float(p["drift"]), bool(p["stuck"]), float(p["dropout"]), int(p["seed"]))

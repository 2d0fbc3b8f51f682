"""Fault detection from the laws' own estimates: a residual against a threshold, with a hold time (no ROS).

- ``observer`` (AFTC S-TSMC): the ESO's lumped disturbance in torque, d_hat = M(q) phi_hat (Nm; the
  law's ``d_hat`` signal). In joint space phi_hat couples the joints through M^-1 (the bias on
  joint 2 first shows on joint 3); in torque space the residual stays on the faulty joint.
- ``nn`` (PFTC NN-S-TSMC): the network's output zeta_hat (Nm), learned through M^-1 S, so it does
  not isolate the joint as well (docs/studies.md measures it).

A joint is declared faulty when |residual| stays above the threshold for ``hold_time``; each joint
is declared once (a latched diagnosis) until :meth:`FaultDetector.reset`. The same rule runs online
(the controller node, :meth:`update`) and over a run's arrays (:meth:`run`), with the same result.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..rules import Param, at_least, boolean

SOURCES = {"d_hat": "observer", "zeta_hat": "nn"}
#: ``detection.*`` of /controller, declared here with the detector (folded into its schema).
PARAMS: dict[str, Param] = {
    "detection.enabled": Param(True, boolean("fault detection from the law's estimate, on /controller/diagnostics")),
    "detection.observer_threshold": Param(5.0, at_least(0.0, "AFTC: |M phi_hat| above this is a fault", "Nm",
                                                        strict=True)),
    "detection.nn_threshold": Param(2.0, at_least(0.0, "NN-S-TSMC: |zeta_hat| above this is a fault", "Nm",
                                                  strict=True)),
    "detection.hold_time": Param(0.01, at_least(0.0, "for at least this long", "s", hi=3600.0)),
    "detection.settle_time": Param(0.05, at_least(0.0, "after a law switch, the new law's detector arms once the "
                                                       "blend is over and this long more has passed (its estimator "
                                                       "starts from zero mid-run, and its transient is no fault)",
                                                  "s", hi=3600.0)),
}
DEFAULTS = {name: p.default for name, p in PARAMS.items()}


class FaultDetector:
    """Residual > threshold for hold_time -> a detection ``{"joint", "t", "source", "residual"}``."""

    def __init__(self, joint_names: list[str], source: str, threshold: float, hold_time: float):
        self.names, self.source, self.threshold, self.hold = list(joint_names), source, threshold, hold_time
        self.reset()

    def reset(self) -> None:
        """No detection, no residual above the threshold yet."""
        self.since = [None] * len(self.names)
        self.raised = [False] * len(self.names)
        self.detections: list[dict[str, Any]] = []

    def update(self, t: float, residual: np.ndarray) -> list[dict[str, Any]]:
        """One sample; the detections it raises."""
        new = []
        for j, r in enumerate(np.abs(residual)):
            if self.raised[j]:
                continue
            if r > self.threshold:
                if self.since[j] is None:
                    self.since[j] = t
                if t - self.since[j] >= self.hold - 1e-12:
                    self.raised[j] = True
                    new.append({"joint": self.names[j], "t": float(t), "source": self.source, "residual": float(r)})
            else:
                self.since[j] = None
        self.detections += new
        return new

    def run(self, t: np.ndarray, residual: np.ndarray) -> list[dict[str, Any]]:
        """The same rule over arrays t (N,), residual (N, n) at once; the detections in time order."""
        over = np.abs(residual) > self.threshold
        found = []
        for j in range(residual.shape[1]):
            if self.raised[j]:
                continue
            starts = np.flatnonzero(over[:, j] & ~np.concatenate(([False], over[:-1, j])))
            for s in starts:   # each stretch above the threshold: long enough?
                end = s + np.argmin(over[s:, j]) if not over[s:, j].all() else len(t)
                hit = np.flatnonzero(t[s:end] - t[s] >= self.hold - 1e-12)
                if hit.size:
                    k = s + hit[0]
                    found.append({"joint": self.names[j], "t": float(t[k]), "source": self.source,
                                  "residual": float(abs(residual[k, j]))})
                    self.raised[j] = True
                    break
        found.sort(key=lambda d: d["t"])
        self.detections += found
        return found


def detector_for(signals: dict[str, Any], joint_names: list[str],
                 flat: dict[str, Any]) -> tuple[str, FaultDetector] | None:
    """(signal name, detector) for a law whose signals carry an estimate, per ``detection.*``; else None."""
    p = {**DEFAULTS, **{k: v for k, v in flat.items() if k.startswith("detection.")}}
    if not p["detection.enabled"]:
        return None
    for signal, source in SOURCES.items():
        if signal in signals:
            return signal, FaultDetector(joint_names, source, float(p[f"detection.{source}_threshold"]),
                                         float(p["detection.hold_time"]))
    return None

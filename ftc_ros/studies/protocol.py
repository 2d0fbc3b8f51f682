"""A benchmark suite's frozen protocol (``benchmark/suite-v3/protocol.yaml``): what a result depends on,
pinned and digested, so that rows of later code compare with the published ones and rows of another
protocol are never mixed.

It pins the plant (engine, control period, integration step, duration), each robot's URDF digest, the
failure criterion (:meth:`Protocol.failed`), the scoring (a fixed reference law, the metrics and their
weights, :mod:`ftc_ros.studies.score`), the significance level and the suite's version. A v3 run id
(:meth:`Protocol.run_id`) digests the protocol, the scenario file, the draw and the law's full
effective gains (its code defaults included); the package version and commit go in each row beside
it, outside the digest.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..arm.model import RobotModel
from ..arm.resources import robot_urdf
from ..laws import gains_for
from ..results.provenance import sha256
from ..wire import yamlio

PROTOCOL_FILE = "protocol.yaml"
KEYS = {"suite", "version", "description", "plant", "robots", "failure", "scoring", "statistics", "draws"}


class ProtocolError(ValueError):
    """A protocol file that is malformed, or a robot whose URDF is not the one it pins."""


@dataclass(frozen=True)
class Failure:
    """The task-level failure criterion: the tracking error's 2-norm over the scored joints above
    ``error_norm_rad`` for longer than ``for_s`` (continuously), the safety brake, or a non-finite state."""

    error_norm_rad: float
    for_s: float

    def failed(self, t: np.ndarray, e: np.ndarray, braked: bool) -> tuple[bool, str]:
        """Whether a run with errors ``e`` (samples, scored joints) at times ``t`` failed, and why."""
        if braked:
            return True, "the safety brake held the arm"
        if not np.all(np.isfinite(e)):
            return True, "a non-finite state"
        above = np.linalg.norm(e, axis=1) > self.error_norm_rad
        if not above.any():
            return False, ""
        dt = float(t[1] - t[0]) if t.size > 1 else 0.0
        longest, run = 0, 0
        for a in above:   # the longest stretch above the bound, in samples
            run = run + 1 if a else 0
            longest = max(longest, run)
        if longest * dt > self.for_s:
            return True, f"|e| > {self.error_norm_rad:g} rad for {longest * dt:.3g} s (> {self.for_s:g} s)"
        return False, ""


@dataclass(frozen=True)
class Protocol:
    """One suite's protocol (:func:`load_protocol`)."""

    suite: str
    version: int
    plant: dict[str, Any]
    robots: dict[str, str]          # robot name ("" = the packaged arm) -> URDF sha256
    limits: dict[str, list[float]]  # robot name -> the real actuators' effort limits (Nm) of the over-limit metrics
    failure: Failure
    scoring: dict[str, Any]
    statistics: dict[str, Any]
    draws: int
    digest: str

    def settings(self) -> dict[str, Any]:
        """The parameters the protocol sets on every scenario (what a scenario file may not change)."""
        return dict(self.plant)

    def check_robot(self, robot: str) -> None:
        """Refuse a robot the protocol does not pin, or whose URDF is not the pinned one."""
        if robot not in self.robots:
            raise ProtocolError(f"{self.suite}: robot {robot or 'tx60l'!r} is not in its protocol's robots")
        found = sha256(robot_urdf(robot or None))
        if found != self.robots[robot]:
            raise ProtocolError(f"{self.suite}: the URDF of {robot or 'tx60l'!r} is {found[:12]}, the protocol "
                                f"pins {self.robots[robot][:12]}: results would not compare")

    def run_id(self, scenario_digest: str, law: str, k: int, values: dict[str, Any], gains: dict[str, Any]) -> str:
        """A v3 run's id: protocol, scenario file, draw, law and its full effective gains."""
        text = json.dumps({"protocol": self.digest, "scenario": scenario_digest, "law": law, "k": k,
                           "values": values, "gains": gains}, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def effective_gains(law: str, flat: dict[str, Any], n: int) -> dict[str, Any]:
    """A law's gains as it runs them (the files' values over its code defaults), as plain values; a law that
    cannot be configured for this arm (no gains of its joint count): the reason, under ``refused`` (its run
    is refused, and its id says why)."""
    try:
        gains = gains_for(law, flat, n)
    except ValueError as exc:
        return {"refused": str(exc)}
    return {f.name: np.asarray(getattr(gains, f.name)).tolist() for f in dataclasses.fields(gains)}


def gains_digest(gains: dict[str, Any]) -> str:
    """A short digest of :func:`effective_gains`."""
    return hashlib.sha256(json.dumps(gains, sort_keys=True).encode()).hexdigest()[:12]


def _limits(given: Any, robot: str) -> list[float]:
    """A robot's real effort limits: a list of numbers, or ``urdf`` (its URDF's, where they are the real ones)."""
    if given == "urdf":
        return [float(x) for x in RobotModel(robot_urdf(robot or None)).model.effortLimit]
    return [float(x) for x in given]


def load_protocol(directory: Path) -> Protocol | None:
    """The protocol of the suite in ``directory`` (None: a suite without one, v1 and v2)."""
    path = Path(directory) / PROTOCOL_FILE
    if not path.is_file():
        return None
    try:
        doc = yamlio.read_file(path, "benchmark protocol")
    except (OSError, yamlio.YamlError) as exc:
        raise ProtocolError(f"{path}: {exc}") from None
    if not isinstance(doc, dict) or set(doc) - KEYS or not {"suite", "plant", "failure", "scoring"} <= set(doc):
        raise ProtocolError(f"{path}: a protocol has {sorted(KEYS)}; unknown: {sorted(set(doc or {}) - KEYS)}")
    failure = doc["failure"] or {}
    try:
        criterion = Failure(float(failure["error_norm_rad"]), float(failure["for_s"]))
    except (KeyError, TypeError, ValueError):
        raise ProtocolError(f"{path}: failure needs error_norm_rad and for_s (numbers)") from None
    robots, limits = {}, {}
    for name, entry in (doc.get("robots") or {}).items():
        key = "" if name == "tx60l" else str(name)
        if not isinstance(entry, dict) or "urdf_sha256" not in entry:
            raise ProtocolError(f"{path}: robots.{name} needs urdf_sha256 (and effort_limits)")
        robots[key] = str(entry["urdf_sha256"])
        limits[key] = _limits(entry.get("effort_limits", "urdf"), key)
    canonical = json.dumps(doc, sort_keys=True, default=str)
    return Protocol(str(doc["suite"]), int(doc.get("version", 0)), dict(doc["plant"]), robots, limits, criterion,
                    dict(doc["scoring"]), dict(doc.get("statistics") or {}), int(doc.get("draws", 30)),
                    hashlib.sha256(canonical.encode()).hexdigest()[:16])

"""The controller's run without ROS: the twin of :class:`~ftc_ros.run.plant_run.PlantRun`.

:class:`ControllerRun` owns everything the controller decides, so that ``ftc-ros simulate`` and
``controller_node`` share it line for line:

- the active law and the switch between laws (:class:`~ftc_ros.laws.switching.LawSwitcher`): a
  new ``control_law`` is blended in, a gain of the active law rebuilds it keeping its state;
- the reference book (:class:`~ftc_ros.wire.messages.ReferenceBook`) the node fills from
  ``/reference``; ``simulate`` hands the exact sample instead;
- *deduplication*: a state the run has already answered (the plant re-sends an unanswered one)
  gets the same command again, and the law does not step twice;
- *the ``max_effort`` guard*: the law's own torque, when non-finite or beyond ``max_effort``, is
  refused (no command; the plant's brake then holds the arm) and the law is reset, so that it
  starts over on the state when it comes again;
- *fault detection* (:mod:`ftc_ros.laws.detection`) on the active law's estimate, started over on a
  new law or new thresholds;
- which steps publish the law's signals (every ``signal_decimation``-th);
- *the period*: the time since the previous state, over which the law advances its integrators
  (:meth:`ControlLaw.step_over`). In lockstep it is the control period. A realtime run that skips
  states integrates over the time that passed, from the stamps, clamped to [0, ``MAX_GAP_PERIODS``
  control periods]: a state older than the last one (out of order) integrates nothing, and after a
  longer gap (the arm was not under control: the plant's brake held it) the integrators advance by
  at most that many periods under inputs that no longer describe the arm.

One call, :meth:`ControllerRun.update`, maps a state to an :class:`Outcome`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ..laws.base import ControlLaw
from ..laws.detection import FaultDetector, detector_for
from ..laws.switching import LawSwitcher
from ..wire.messages import ReferenceBook
from ..wire.timebase import ns_to_seconds

MAX_GAP_PERIODS = 10   # the longest time a step integrates over, in control periods


class Answer(NamedTuple):
    """The command given for a state: its stamp and torque."""

    stamp_ns: int
    tau: np.ndarray


class Diagnosis(NamedTuple):
    """The detector of the active law: the law, the signal it reads and the detector (None: none)."""

    law: str
    signal: str | None
    detector: FaultDetector | None


@dataclass(slots=True)
class Outcome:
    """What one state brings. ``tau`` is the command to send (None: send nothing); ``repeated``: the
    answer to a state already answered; ``waiting``: no reference yet (the caller keeps the state);
    ``refused``: the law's output broke the guard (why, in words); ``detections`` raised now;
    ``signals_due``: publish the law's signals for this step."""

    stamp_ns: int
    tau: np.ndarray | None = None
    repeated: bool = False
    waiting: str | None = None
    refused: str | None = None
    detections: Sequence[dict[str, Any]] = ()
    signals_due: bool = False


class ControllerRun:
    """The controller's decisions for one run; see the module docstring.

    ``build(name, flat)`` makes a law from the parameters (the node's and ``simulate``'s own
    factory); ``flat`` holds the /controller parameters (``control_law``, gains, ``max_effort``,
    ``switch_blend_time``, ``signal_decimation``, ``publish_signals``, ``detection.*``). With
    ``detect`` false the run does not diagnose online (``simulate`` runs the same detector over the
    run's arrays afterwards, :meth:`FaultDetector.run`, with the same result).
    """

    def __init__(self, joint_names: list[str], flat: dict[str, Any], build: Callable[[str, dict], ControlLaw],
                 law: ControlLaw | None = None, blend_time: float | None = None, detect: bool = True):
        self.names, self.build, self.detect = list(joint_names), build, detect
        self.flat = dict(flat)
        first = law or build(str(flat["control_law"]), self.flat)
        self.switcher = LawSwitcher(first, float(flat["switch_blend_time"] if blend_time is None else blend_time))
        self.reference = ReferenceBook(self.names)
        self.answered: Answer | None = None
        self.newest_ns: int | None = None   # the newest state stepped on
        self.diagnosis: Diagnosis | None = None
        self.armed_at = 0.0   # the diagnosis's start: a law switched in waits for its blend and settle_time
        self.steps = 0
        self.refused_outputs = 0
        self._read(self.flat)

    def _read(self, flat: dict[str, Any]) -> None:
        self.max_effort = float(flat["max_effort"])
        self.publish_signals = bool(flat["publish_signals"])
        self.decimation = int(flat["signal_decimation"])

    @property
    def law(self) -> ControlLaw:
        """The active law."""
        return self.switcher.active

    # ----- one state ------------------------------------------------------------------------------
    def update(self, stamp_ns: int, q: np.ndarray, qd: np.ndarray, ref=None, period: float | None = None) -> Outcome:
        """The command for the state sampled at ``stamp_ns`` (reference: ``ref``, else the book's
        sample at that stamp; ``period``: the time since the previous state, else from the stamps,
        :meth:`period`); see :class:`Outcome`."""
        if self.answered is not None and self.answered.stamp_ns == stamp_ns:
            return Outcome(stamp_ns, self.answered.tau, repeated=True)   # a re-sent state: answer again
        ref = ref if ref is not None else self.reference.at(stamp_ns)
        if ref is None:
            return Outcome(stamp_ns, waiting=f"no /reference sample for t={ns_to_seconds(stamp_ns):.6f} s: not "
                                              f"acting until one arrives (have {len(self.reference)} samples)")
        t = ns_to_seconds(stamp_ns)
        tau = self.switcher.step(t, q, qd, ref, self.period(stamp_ns) if period is None else period)
        limit = self.max_effort
        if not all(-limit <= v <= limit for v in tau.tolist()):   # NaN and infinity fail it too
            return self._refuse(stamp_ns, tau)
        detections = self._detect(t) if self.detect else ()
        self.answered = Answer(stamp_ns, tau)
        self.steps += 1
        return Outcome(stamp_ns, tau, detections=detections,
                       signals_due=self.publish_signals and self.steps % self.decimation == 0)

    def update_batch(self, stamp_ns: int, q: np.ndarray, qd: np.ndarray, ref) -> tuple[np.ndarray, np.ndarray]:
        """A batch of runs' states sampled at ``stamp_ns`` (rows of (B, n), the law :meth:`batched`): the
        torques (B, n) and which rows pass the ``max_effort`` guard (B,). A row that fails it is the
        caller's to finish alone (:func:`ftc_ros.run.batch.simulate_batch` re-runs it singly): nothing is
        reset here, as one row's reset would be every row's."""
        tau = self.switcher.step(ns_to_seconds(stamp_ns), q, qd, ref, self.period(stamp_ns))
        limit = self.max_effort
        self.steps += 1
        return tau, np.all((tau >= -limit) & (tau <= limit), axis=-1)   # NaN fails it, as in update

    def period(self, stamp_ns: int) -> float:
        """The time since the newest state stepped on, clamped to [0, MAX_GAP_PERIODS periods]; the
        control period itself for the first state and whenever the stamps are one period apart."""
        ts = self.law.ts
        newest, self.newest_ns = self.newest_ns, stamp_ns if self.newest_ns is None else max(self.newest_ns, stamp_ns)
        if newest is None:
            return ts
        elapsed = ns_to_seconds(stamp_ns - newest)
        if elapsed == ts:
            return ts
        return min(max(elapsed, 0.0), MAX_GAP_PERIODS * ts)

    def _refuse(self, stamp_ns: int, tau: np.ndarray) -> Outcome:
        """The ``max_effort`` guard: nothing goes out, the law starts over."""
        self.refused_outputs += 1
        why = (f"t={ns_to_seconds(stamp_ns):.6f} s: {self.law.name} computed {tau.tolist()} Nm (non-finite or "
               f"beyond max_effort = {self.max_effort:g} Nm): not published, law reset; {self.refused_outputs} "
               "outputs refused so far")
        self.switcher.abort()
        return Outcome(stamp_ns, refused=why)

    def _detect(self, t: float) -> list[dict[str, Any]]:
        """The active law's detections at ``t``. A law switched in mid-run is not diagnosed before its blend
        is over and ``detection.settle_time`` more has passed: its estimator starts from zero, and while
        the blend applies another law's torque, the gap reads as a disturbance on every joint."""
        law = self.law
        if self.diagnosis is None or self.diagnosis.law != law.name:
            found = detector_for(law.signals(), self.names, self.flat)
            self.diagnosis = Diagnosis(law.name, *found) if found else Diagnosis(law.name, None, None)
            blend = self.switcher.blend_time if self.switcher.outgoing is not None else 0.0
            self.armed_at = t + blend + float(self.flat["detection.settle_time"]) if self.steps else t
        if self.diagnosis.detector is None or t < self.armed_at - 1e-12:
            return []
        return self.diagnosis.detector.update(t, law.signals()[self.diagnosis.signal])

    # ----- parameters -----------------------------------------------------------------------------
    def change(self, flat: dict[str, Any], names: set[str]) -> str | None:
        """A change of /controller parameters, already checked (``flat``: every value after it;
        ``names``: what changed). Returns ``"switch"``, ``"gains"`` or None (the law is untouched)."""
        if flat["control_law"] != self.law.name or any(n.startswith("detection.") for n in names):
            self.diagnosis = None   # a new law, or new thresholds: the diagnosis starts over
        self.flat = dict(flat)
        self._read(self.flat)
        return self.switcher.apply(self.flat, names, self.build)

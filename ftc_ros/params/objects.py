"""The core objects that flat parameters describe: a fault set (Eq. 2, 55), the uncertainty (Eq. 46),
torque limits, the reference (Eq. 45). Building one is how its parameters are checked (a
:class:`~ftc_ros.rules.ParamError` or a fault's own error names what is wrong); the plant node,
``simulate`` and the schema's checks all build them here.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..arm.faults import ActuatorFault, FaultError, FaultSet, JointLock, Signal, free_joint, joint_index
from ..arm.model import RobotModel
from ..arm.trajectory import CosineTrajectory
from ..arm.uncertainty import Uncertainty
from ..rules import ParamError

SIGNAL_KEYS = ("form", "offset", "amplitude", "omega", "phase", "time_origin", "ramp_time")


def signal_from_params(flat: dict[str, Any], prefix: str) -> Signal:
    """A :class:`Signal` from ``prefix.form``, ``prefix.offset``, ... (missing keys: defaults)."""
    kwargs = {k: flat[f"{prefix}.{k}"] for k in SIGNAL_KEYS if f"{prefix}.{k}" in flat}
    for k in ("offset", "amplitude", "omega", "phase", "ramp_time"):
        if k in kwargs:
            if isinstance(kwargs[k], bool) or not isinstance(kwargs[k], (int, float)):
                raise ParamError(f"{prefix}.{k}", kwargs[k], "a number")
            kwargs[k] = float(kwargs[k])
    try:
        return Signal(**kwargs)
    except FaultError as exc:
        raise FaultError(f"parameters {prefix}.*: {exc}") from None


#: The fault slots of /plant: Eq. 2's fault (``fault.*``) and a second one on another joint (``fault2.*``,
#: not in the paper: two simultaneous faults).
FAULT_SLOTS = ("fault", "fault2")


def fault_from_params(flat: dict[str, Any], joint_names: list[str], now: float = 0.0) -> FaultSet:
    """The ``fault.*`` and ``fault2.*`` parameters as a :class:`FaultSet` (a slot whose ``enabled`` is
    false adds nothing; at most one fault per joint).

    ``<slot>.onset_mode``: ``absolute`` (default) or ``relative`` (onset = now + <slot>.onset).
    Each description is validated even when disabled, so a bad value is refused when it is set.
    """
    faults, locks = [], []
    for slot in FAULT_SLOTS:
        fault, lock = _slot(flat, slot, joint_names, now)
        faults += [fault] if fault is not None else []
        locks += [lock] if lock is not None else []
    try:
        return FaultSet(faults, n=len(joint_names), locks=locks)
    except FaultError as exc:
        raise FaultError(f"fault and fault2: {exc}") from None


def _slot(flat: dict[str, Any], slot: str, joint_names: list[str], now: float):
    """One slot's (actuator fault, lock): each None unless the slot is enabled as that kind."""
    mode = flat.get(f"{slot}.onset_mode", "absolute")   # its values: the slot's rules (params.schema)
    onset = float(flat.get(f"{slot}.onset", 0.0)) + (now if mode == "relative" else 0.0)
    enabled = bool(flat.get(f"{slot}.enabled", False))
    raw_joint = flat.get(f"{slot}.joint", joint_names[0] if slot == "fault" else "")
    if raw_joint == "":   # fault2's default: no joint named, allowed only while the slot is off
        if enabled:
            raise ParamError(f"{slot}.joint", raw_joint, f"a joint of {joint_names} when {slot}.enabled is true")
        raw_joint = joint_names[0]
    joint = joint_index(raw_joint, joint_names)
    kind = flat.get(f"{slot}.kind", "actuator")
    rho, bias = signal_from_params(flat, f"{slot}.rho"), signal_from_params(flat, f"{slot}.bias")
    period = float(flat.get(f"{slot}.intermittent.period", 0.0))
    duty = float(flat.get(f"{slot}.intermittent.duty", 0.5))
    if not 0 < duty <= 1:   # the windows' own rule (ActuatorFault checks it too, in its words)
        raise ParamError(f"{slot}.intermittent.duty", duty, "in (0, 1]: an intermittent fault acts part of each period")
    try:
        fault = ActuatorFault(joint=joint, onset=onset, rho=rho, bias=bias, period=period, duty=duty)
    except FaultError as exc:
        raise FaultError(f"{slot}.rho (form {rho.form}, offset {rho.offset:g}, amplitude {rho.amplitude:g}) "
                         f"is not allowed: {exc}") from None
    if not enabled:
        return None, None
    if kind == "locked":   # a brake holds the joint from the onset; rho and bias do not apply
        return None, JointLock(joint, onset)
    if kind == "free":   # no torque from the onset; rho and bias do not apply
        return free_joint(joint, onset, period, duty), None
    return fault, None


def uncertainty_from_params(flat: dict[str, Any], n: int) -> Uncertainty | None:
    """Eq. 46 from ``uncertainty.*`` (None when disabled)."""
    coefficients = [per_joint(flat, f"uncertainty.{k}", n, 0.0) for k in ("coulomb", "viscous")]
    if not flat.get("uncertainty.enabled", False):
        return None
    return Uncertainty(*coefficients)


def saturation_from_params(flat: dict[str, Any], model: RobotModel) -> np.ndarray | None:
    """The effort limits the delivered torque saturates at (``actuator.saturate``), or None.

    ``actuator.effort_limits``: one value per joint or one for all; 0 (the default) is the URDF's limit.
    """
    raw = flat.get("actuator.effort_limits") or [0.0]   # checked switched on or not
    given = per_joint({"actuator.effort_limits": raw}, "actuator.effort_limits", model.n)
    if np.any(given < 0):
        raise ParamError("actuator.effort_limits", list(raw), ">= 0 Nm per joint (0: the URDF's)")
    if not flat.get("actuator.saturate", False):
        return None
    urdf = np.asarray(model.model.effortLimit, float)
    limits = np.where(given > 0, given, urdf)
    if not np.all(limits > 0):
        raise ValueError(f"actuator.saturate: the URDF gives no effort limit for joint(s) "
                         f"{[model.joint_names[i] for i in np.flatnonzero(limits <= 0)]}; set actuator.effort_limits")
    return limits


def per_joint(flat: dict[str, Any], name: str, n: int, default: float | None = None) -> np.ndarray:
    """A finite per-joint vector parameter, shape (n,); one value is broadcast to every joint."""
    raw = flat.get(name, [default] * n if default is not None else None)
    try:
        arr = np.atleast_1d(np.asarray(raw, dtype=float))
    except (TypeError, ValueError):
        raise ParamError(name, raw, "numbers") from None
    if arr.size == 1:
        arr = np.full(n, arr[0])
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ParamError(name, raw, f"{n} finite numbers (one per joint) or 1")
    return arr


def trajectory_from_params(flat: dict[str, Any], n: int) -> CosineTrajectory:
    """Eq. 45-shaped reference from ``trajectory.*``."""
    flat = {"trajectory.amplitude": CosineTrajectory.paper().amplitude.tolist(), **flat}
    amp = per_joint(flat, "trajectory.amplitude", n)
    offset = None if flat.get("trajectory.offset") is None else per_joint(flat, "trajectory.offset", n)
    omega = flat.get("trajectory.omega", 0.5)
    if isinstance(omega, bool) or not isinstance(omega, (int, float)) or not math.isfinite(omega):
        raise ParamError("trajectory.omega", omega, "a finite number")
    return CosineTrajectory(amp, omega=float(omega), offset=offset)

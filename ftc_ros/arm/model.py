"""Rigid-body model of a serial arm with n revolute joints (Pinocchio), paper Eq. 1.

    M(q) q_ddot + C(q, q_dot) q_dot + G(q) = tau,    H(q, q_dot) = C(q, q_dot) q_dot + G(q)

Arrays: q, q_dot, tau have shape (n,); M has shape (n, n).

The controlled joints of a URDF (the rule for a robot with joints the laws cannot use): its
revolute joints, one angle each, that no ``<mimic>`` ties to another joint and whose name does not
say "finger" or "gripper". Every other movable joint (a prismatic finger, a mimic joint, a
continuous joint with its two-number angle, a revolute gripper) is locked
at its neutral position (zero): the model is reduced to the controlled joints
(``pinocchio.buildReducedModel``), so that the laws, the plant and the commands all see the same
n joints; ``locked_joints`` names the others. The Franka Panda's two fingers are locked this way.
"""

from __future__ import annotations

import copy
import hashlib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..native import NativeIntegrator


class RobotModel:
    """Pinocchio model/data pair of a URDF with n one-dimensional (revolute) joints."""

    def __init__(self, urdf_path: str | Path):
        path = Path(urdf_path)
        if not path.is_file():
            raise FileNotFoundError(f"URDF not found: {path}")
        self.urdf_path = path
        self.urdf_digest = hashlib.sha256(path.read_bytes()).hexdigest()
        check_urdf(path)
        full = build_quietly(path)
        self.locked_joints = locked_joints(full, path)
        if self.locked_joints:
            ids = [full.getJointId(name) for name in self.locked_joints]
            full = pin.buildReducedModel(full, ids, pin.neutral(full))
        if full.nv == 0:
            raise ValueError(f"{path}: no revolute joint to control (locked: {self.locked_joints})")
        self.model = full
        self.data = self.model.createData()
        self.joint_names: list[str] = [str(n) for n in self.model.names[1:]]
        self.n = self.model.nv
        self._lower = np.tril_indices(self.n, -1)
        self._compiled: NativeIntegrator | None | bool = None   # for batches: M and H of every row in one call

    def inertia(self, q: np.ndarray) -> np.ndarray:
        """M(q), symmetric positive definite, shape (n, n); for a batch q (..., n): (..., n, n)."""
        if q.ndim > 1:
            return _rows(self.inertia, q)
        m = pin.crba(self.model, self.data, q).copy()  # Pinocchio fills the upper triangle
        m[self._lower] = m.T[self._lower]
        return m

    def bias(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """H(q, q_dot) = C(q, q_dot) q_dot + G(q), shape (n,) (a batch: (..., n))."""
        if q.ndim == 2 and self._terms() is not None:
            return self.inertia_and_bias(q, qd)[1]
        if q.ndim > 1:
            return _rows(self.bias, q, qd)
        return pin.nonLinearEffects(self.model, self.data, q, qd).copy()

    def inertia_and_bias(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M(q), H(q, q_dot)) in one pass (a batch (B, n): every row in one compiled call, with the
        Pinocchio functions :meth:`inertia` and :meth:`bias` call, so with their bits; row by row in
        Python without the compiled library)."""
        if q.ndim == 2 and self._terms() is not None:
            terms = self._terms().terms_batch(q, qd)
            if terms is not None:
                return terms
        return self.inertia(q), self.bias(q, qd)

    def _terms(self) -> NativeIntegrator | None:
        if self._compiled is None:
            self._compiled = NativeIntegrator.create(self.model) or False
        return self._compiled or None

    def with_payload(self, scale: float) -> RobotModel:
        """A copy whose last link's mass and rotational inertia (about its centre of mass) are ``scale``
        times the URDF's: a payload the controller's model does not know (the plant's ``payload_scale``;
        1.5 is the benchmark's +50 %). The centre of mass stays where it is."""
        if scale == 1.0:
            return self
        other = copy.copy(self)
        other.model = pin.Model(self.model)
        last = other.model.njoints - 1
        body = other.model.inertias[last]
        other.model.inertias[last] = pin.Inertia(body.mass * scale, body.lever, body.inertia * scale)
        other.data, other._compiled = other.model.createData(), None
        return other

    def forward_dynamics(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q_ddot = M^-1 (tau - H), by the articulated-body algorithm."""
        return pin.aba(self.model, self.data, q, qd, tau).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q), shape (n,) (a batch: (..., n))."""
        if q.ndim > 1:
            return _rows(self.gravity, q)
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()


def _rows(fn, *arrays: np.ndarray) -> np.ndarray:
    """``fn`` of one run applied to each row of a batch (leading axes flattened and restored): the
    single run's Pinocchio call, so every row has its bits."""
    lead = arrays[0].shape[:-1]
    flat = [a.reshape(-1, a.shape[-1]) for a in arrays]
    out = np.stack([fn(*row) for row in zip(*flat)])
    return out.reshape(*lead, *out.shape[1:])


#: A joint whose name holds one of these is an end effector's, not the arm's (Unitree Z1's jointGripper).
END_EFFECTOR_WORDS = ("finger", "gripper")
REVOLUTE = ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned")


INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _number(text: str | None) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def check_urdf(path: Path) -> None:
    """Refuse, in one line, a URDF that is not one (not XML, no ``<robot>``), or a link whose inertial
    is not physical: a mass that is not a finite number >= 0 (0 only for a frame: zero inertia too,
    as UR's ``ee_link`` and the Panda's ``link8``), a missing ``<inertia>``, inertia entries that are
    not finite, or an inertia matrix with a negative eigenvalue. (urdfdom would warn and Pinocchio
    would build another arm than the file says.)"""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{path}: not a URDF: not XML ({exc})") from None
    if root.tag != "robot":
        raise ValueError(f"{path}: not a URDF: the top element is <{root.tag}>, not <robot>")
    for link in root.iter("link"):
        inertial, name = link.find("inertial"), link.get("name")
        if inertial is None:
            continue
        mass = inertial.find("mass")
        value = mass.get("value") if mass is not None else None
        if not (np.isfinite(_number(value)) and _number(value) >= 0):
            raise ValueError(f"{path}: link {name}: mass {value!r} must be a finite number >= 0 (kg)")
        inertia = inertial.find("inertia")
        if inertia is None:
            raise ValueError(f"{path}: link {name}: <inertial> has no <inertia> (ixx ... izz, kg m^2)")
        i = {k: _number(inertia.get(k)) for k in INERTIA_KEYS}
        bad = [k for k, v in i.items() if not np.isfinite(v)]
        if bad:
            raise ValueError(f"{path}: link {name}: inertia {', '.join(bad)} must be finite numbers (kg m^2)")
        matrix = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]],
                           [i["ixz"], i["iyz"], i["izz"]]])
        if _number(value) == 0 and np.any(matrix != 0):   # a massless link is a frame (UR's ee_link, Panda's link8)
            raise ValueError(f"{path}: link {name}: mass 0 with a non-zero inertia (a massless link is a frame: "
                             "its inertia is zero too)")
        lowest = float(np.linalg.eigvalsh(matrix)[0])
        if lowest < -1e-12 * max(1.0, float(np.abs(matrix).max())):
            raise ValueError(f"{path}: link {name}: the inertia matrix is not positive semi-definite (an "
                             f"eigenvalue of {lowest:.3g} kg m^2)")


def build_quietly(path: Path) -> pin.Model:
    """``pinocchio.buildModelFromUrdf`` with urdfdom's own stderr lines caught: a URDF it complains
    about (or that Pinocchio refuses) is one line naming the file and the first complaint."""
    import os
    import tempfile
    with tempfile.TemporaryFile() as caught:
        saved = os.dup(2)
        os.dup2(caught.fileno(), 2)
        try:
            model, error = pin.buildModelFromUrdf(str(path)), None
        except Exception as exc:  # noqa: BLE001 - Pinocchio raises its C++ errors as plain Exception types
            model, error = None, exc
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        caught.seek(0)
        said = [line.strip() for line in caught.read().decode(errors="replace").splitlines() if line.strip()]
    if error is not None or said:
        first = said[0] if said else str(error).strip().splitlines()[0]
        raise ValueError(f"{path}: not a usable URDF: {first}")
    return model


def locked_joints(model: pin.Model, urdf_path: Path) -> list[str]:
    """The movable joints the laws cannot use (see the module docstring), in the model's order."""
    mimic = {joint.get("name") for joint in ET.parse(urdf_path).getroot().iter("joint")
             if joint.find("mimic") is not None}
    return [str(model.names[i]) for i in range(1, model.njoints)
            if model.joints[i].shortname() not in REVOLUTE or str(model.names[i]) in mimic
            or any(word in str(model.names[i]).lower() for word in END_EFFECTOR_WORDS)]

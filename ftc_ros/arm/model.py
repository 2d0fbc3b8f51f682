"""Rigid-body model of a serial arm with n revolute joints (Pinocchio), paper Eq. 1.

    M(q) q_ddot + C(q, q_dot) q_dot + G(q) = tau,    H(q, q_dot) = C(q, q_dot) q_dot + G(q)

Arrays: q, q_dot, tau have shape (n,); M has shape (n, n).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pinocchio as pin


class RobotModel:
    """Pinocchio model/data pair of a URDF with n one-dimensional (revolute) joints."""

    def __init__(self, urdf_path: str | Path):
        path = Path(urdf_path)
        if not path.is_file():
            raise FileNotFoundError(f"URDF not found: {path}")
        self.urdf_path = path
        self.urdf_digest = hashlib.sha256(path.read_bytes()).hexdigest()
        self.model = pin.buildModelFromUrdf(str(path))
        if self.model.nq != self.model.nv:
            raise ValueError(f"{path}: only 1-DOF joints are supported (nq={self.model.nq}, nv={self.model.nv})")
        self.data = self.model.createData()
        self.joint_names: list[str] = [str(n) for n in self.model.names[1:]]
        self.n = self.model.nv
        self._lower = np.tril_indices(self.n, -1)

    def inertia(self, q: np.ndarray) -> np.ndarray:
        """M(q), symmetric positive definite, shape (n, n)."""
        m = pin.crba(self.model, self.data, q).copy()  # Pinocchio fills the upper triangle
        m[self._lower] = m.T[self._lower]
        return m

    def bias(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """H(q, q_dot) = C(q, q_dot) q_dot + G(q), shape (n,)."""
        return pin.nonLinearEffects(self.model, self.data, q, qd).copy()

    def inertia_and_bias(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M(q), H(q, q_dot)) in one pass."""
        return self.inertia(q), self.bias(q, qd)

    def forward_dynamics(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q_ddot = M^-1 (tau - H), by the articulated-body algorithm."""
        return pin.aba(self.model, self.data, q, qd, tau).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """G(q), shape (n,)."""
        return pin.computeGeneralizedGravity(self.model, self.data, q)

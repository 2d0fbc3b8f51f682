"""The forward dynamics a plant integrates: Pinocchio's, the package's own, or MuJoCo's (``engine``).

``pinocchio`` (the default and the reference): Pinocchio's articulated-body algorithm, compiled
into the RK4 step (:mod:`ftc_ros.native`), bit for bit what ``pinocchio.aba`` gives from Python.
``serial``: the same algorithm written out for trees of revolute joints in the compiled step
(``serial_aba_t`` of ``serial_aba.hpp``, no joint-model dispatch): 2-2.5x cheaper per evaluation,
and in a batch several runs per vector instruction (``serial_lanes.cpp``, 4 per AVX2 vector: 5-6x
cheaper per row than Pinocchio's),
equal to Pinocchio's within a few 1e-15 relative per evaluation (``test/test_native.py``), so a run
differs from the reference only at round-off, which chaotic loops (AFTC at 1 ms) amplify; for
studies that want the speed (docs/performance-notes.md). ``mujoco``: MuJoCo's.

All give q_ddot = M(q)^-1 (tau - H(q, q_dot)) for the arm of a URDF; everything around them (the
RK4 of :class:`~ftc_ros.arm.plant.Plant`, the faults of Eq. 2, the uncertainty of Eq. 46, the
saturation, the encoders) is one implementation for both. MuJoCo's own integrators hold
``qfrc_applied`` over their stages while Eq. 46 depends on the state at each stage, so the plant
runs its RK4 around MuJoCo's forward dynamics (``mj_forward``'s ``qacc``) as it does around
Pinocchio's ABA.

MuJoCo compiles the URDF itself, or an MJCF (``mjcf_file``) whose joints carry the URDF's names.
Before compiling a URDF its visual and collision geometry is removed: MuJoCo cannot load ``.dae``
meshes (the Panda's visuals) nor resolve ``package://`` paths, and the plant needs neither (the
paper's arm touches nothing), and so are the joints' ``<dynamics>`` (damping and friction: MuJoCo
would apply them, Pinocchio's ABA does not; friction is Eq. 46's on both). MuJoCo keeps a URDF
joint's limits as constraints (``jnt_range``): within them nothing changes; beyond them MuJoCo
pushes back where Pinocchio does not, which the plant's safety brake (``safety.position_margin``
past the limit) stops soon after either way.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

ENGINES = ("pinocchio", "serial", "mujoco")


def mujoco_available() -> bool:
    """Whether the ``mujoco`` package is installed (the ``mujoco`` extra)."""
    try:
        import mujoco  # noqa: F401 - optional dependency
    except ImportError:
        return False
    return True


def urdf_for_mujoco(urdf_path: str | Path, locked: tuple[str, ...] | list[str] = ()) -> str:
    """The URDF's XML without visual and collision elements, without joint ``<dynamics>`` (MuJoCo
    would apply their damping and friction, Pinocchio's ABA does not: friction is the uncertainty
    of Eq. 46 on either engine), the ``locked`` joints made fixed (at zero, as
    :class:`~ftc_ros.arm.model.RobotModel` locks them) and no ``<mimic>`` left: MuJoCo compiles the
    rest."""
    root = ET.parse(urdf_path).getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    for joint in root.findall("joint"):
        for element in joint.findall("dynamics"):   # friction is Eq. 46's, for both engines
            joint.remove(element)
        if joint.get("name") in locked:
            joint.set("type", "fixed")
            for tag in ("mimic", "limit", "axis", "dynamics"):
                for element in joint.findall(tag):
                    joint.remove(element)
    return ET.tostring(root, encoding="unicode")


class MujocoDynamics:
    """q_ddot from MuJoCo's ``mj_forward`` for the joints ``joint_names`` (in that order)."""

    def __init__(self, urdf_path: str | Path, joint_names: list[str], mjcf_path: str | Path | None = None,
                 locked: tuple[str, ...] | list[str] = ()):
        import mujoco  # optional: the mujoco extra
        self._mujoco = mujoco
        if mjcf_path:
            self.model = mujoco.MjModel.from_xml_path(str(mjcf_path))
        else:
            self.model = mujoco.MjModel.from_xml_string(urdf_for_mujoco(urdf_path, locked))
        self.data = mujoco.MjData(self.model)
        names = [self.model.joint(i).name for i in range(self.model.njnt)]
        missing = [j for j in joint_names if j not in names]
        if missing:
            raise ValueError(f"the MuJoCo model has no joints {missing} (it has {names})")
        if self.model.nv != len(joint_names):
            raise ValueError(f"the MuJoCo model has {self.model.nv} degrees of freedom, the arm {len(joint_names)}: "
                             f"its joints {names} must be the arm's {joint_names}")
        self.qadr = np.array([self.model.joint(j).qposadr[0] for j in joint_names])
        self.vadr = np.array([self.model.joint(j).dofadr[0] for j in joint_names])
        self.in_order = bool(np.array_equal(self.vadr, np.arange(len(joint_names)))
                             and np.array_equal(self.qadr, self.vadr))

    def terms(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M(q), H(q, q_dot)) from MuJoCo (``mj_fullM`` and ``qfrc_bias``), in the arm's joint order."""
        d = self.data
        d.qpos[self.qadr], d.qvel[self.vadr], d.qfrc_applied[:] = q, qd, 0.0
        self._mujoco.mj_forward(self.model, d)
        full = np.zeros((self.model.nv, self.model.nv))
        self._mujoco.mj_fullM(self.model, d, full)   # the signature of the mujoco>=4 the extra asks for
        return full[np.ix_(self.vadr, self.vadr)], d.qfrc_bias[self.vadr].copy()

    def qdd(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q_ddot for generalised forces ``tau`` (the delivered torque less Xi)."""
        d = self.data
        if self.in_order:
            d.qpos[:], d.qvel[:], d.qfrc_applied[:] = q, qd, tau
            self._mujoco.mj_forward(self.model, d)
            return d.qacc.copy()
        d.qpos[self.qadr], d.qvel[self.vadr], d.qfrc_applied[self.vadr] = q, qd, tau
        self._mujoco.mj_forward(self.model, d)
        return d.qacc[self.vadr].copy()

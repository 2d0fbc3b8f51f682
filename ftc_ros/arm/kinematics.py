"""Link poses for /tf, as robot_state_publisher computes them from /joint_states (no ROS).

For every URDF joint the transform from its parent link to its child link: the joint's origin
times its motion at q, here from Pinocchio's forward kinematics (oMf of the two links' frames,
T = oMf(parent)^-1 oMf(child)). Fixed joints do not move: they go to /tf_static once; the
moving ones to /tf for every state, stamped with the state's stamp.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..wire.messages import order_by_name
from ..wire.tfmsg import TfEncoder, Transform


def urdf_joints(urdf: str | Path, xml: str | None = None) -> list[tuple[str, str, str, str]]:
    """(joint name, type, parent link, child link) of every joint, in the file's (or ``xml``'s) order."""
    root = ET.fromstring(xml) if xml is not None else ET.parse(str(urdf)).getroot()
    out = []
    for j in root.findall("joint"):
        out.append((j.get("name"), j.get("type"), j.find("parent").get("link"), j.find("child").get("link")))
    return out


class LinkPoses:
    """Transforms of a URDF's joints at a configuration q (shape (n,) in the model's joint order)."""

    def __init__(self, urdf: str | Path | None = None, model: pin.Model | None = None, xml: str | None = None):
        """From a URDF file, or from its text ``xml`` (the /robot_description a node received)."""
        if model is None:
            model = pin.buildModelFromXML(xml) if xml is not None else pin.buildModelFromUrdf(str(urdf))
        self.model, self.data = model, model.createData()
        joints = urdf_joints(urdf, xml)
        frame = {self.model.frames[i].name: i for i in range(len(self.model.frames))}
        missing = [link for _, _, p, c in joints for link in (p, c) if link not in frame]
        if missing:
            raise ValueError(f"{urdf}: links {sorted(set(missing))} have no Pinocchio frame")
        self.moving = [(p, c, frame[p], frame[c]) for _, kind, p, c in joints if kind != "fixed"]
        self.fixed = [(p, c, frame[p], frame[c]) for _, kind, p, c in joints if kind == "fixed"]

    def _poses(self, q: np.ndarray, pairs) -> list[tuple[float, ...]]:
        """(x, y, z, qx, qy, qz, qw) of each parent -> child pair at q."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        oMf, out = self.data.oMf, []
        for _, _, ip, ic in pairs:
            rel = oMf[ip].actInv(oMf[ic])
            out.append((*rel.translation.tolist(), *pin.Quaternion(rel.rotation).coeffs().tolist()))  # x, y, z, w
        return out

    def _pairs(self, q: np.ndarray, pairs) -> list[Transform]:
        return [Transform(parent, child, pose[:3], pose[3:])
                for (parent, child, _, _), pose in zip(pairs, self._poses(q, pairs))]

    def moving_poses(self, q: np.ndarray) -> list[tuple[float, ...]]:
        """/tf's poses at q as (x, y, z, qx, qy, qz, qw), in the order of ``moving``."""
        return self._poses(q, self.moving)

    def moving_transforms(self, q: np.ndarray) -> list[Transform]:
        """/tf at q: one transform per non-fixed joint, parent link -> child link."""
        return self._pairs(q, self.moving)

    def static_transforms(self) -> list[Transform]:
        """/tf_static: the fixed joints (independent of q)."""
        return self._pairs(pin.neutral(self.model), self.fixed)

    def world_pose(self, link: str, q: np.ndarray) -> pin.SE3:
        """Placement of ``link`` in the model's root frame at q (for checking a chain of transforms)."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        return self.data.oMf[self.model.getFrameId(link)].copy()


class TfDeriver:
    """The link poses of the URDF a /robot_description carries, at each /joint_states (a JointStateView):
    what the recorder and the live view derive /tf from."""

    def __init__(self):
        self.poses: LinkPoses | None = None
        self.encoder: TfEncoder | None = None
        self.names: list[str] = []
        self.pending: list[tuple[bytes, int, int]] = []   # /joint_states received before /robot_description

    def start(self, urdf_xml: str) -> None:
        self.poses = LinkPoses(xml=urdf_xml)
        self.encoder = TfEncoder([(parent, child) for parent, child, _, _ in self.poses.moving])
        self.names = [str(n) for n in self.poses.model.names[1:]]

    def encode(self, msg) -> bytes | None:
        """/tf of one state; None when its joints are not the URDF's."""
        q = order_by_name(msg.name, msg.position, self.names)
        return None if q is None else self.encoder.encode(msg.stamp_ns, self.poses.moving_poses(q))

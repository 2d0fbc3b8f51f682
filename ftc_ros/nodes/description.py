"""/robot_description and, where tf2_msgs is installed, /tf and /tf_static: what robot_state_publisher
would publish for the plant's arm, computed with Pinocchio (:mod:`ftc_ros.arm.kinematics`). /tf goes
out with /clock (``clock_period``, 100 Hz by default), stamped with the state's sim time."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ..arm.kinematics import LinkPoses
from .common import to_stamp

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


class RobotDescription:
    """Publishes the URDF once (transient local) and, with tf2_msgs, the link poses of each q."""

    def __init__(self, node: Node, urdf: Path, joint_names: list[str] | None = None):
        self.node = node
        node.create_publisher(String, "/robot_description", LATCHED).publish(String(data=urdf.read_text()))
        try:
            from geometry_msgs.msg import TransformStamped
            from tf2_msgs.msg import TFMessage
        except ImportError:   # the PyPI wheels have no tf2_msgs: bags and the live view derive /tf themselves
            self.pub_tf = None
            node.get_logger().info("tf2_msgs is not installed: no /tf or /tf_static on the graph (the recorder "
                                   "and the live view derive them; scripts/setup-venv builds tf2_msgs where it "
                                   "finds cmake and a compiler)")
            return
        self.TFMessage, self.TransformStamped = TFMessage, TransformStamped
        self.poses = LinkPoses(urdf)
        urdf_joints = [str(n) for n in self.poses.model.names[1:]]
        # the plant's q covers its controlled joints; the URDF's others (a gripper's) are locked at zero
        self.slots = [urdf_joints.index(n) for n in (joint_names or urdf_joints)]
        self.full_q = np.zeros(len(urdf_joints))
        self.pub_tf = node.create_publisher(TFMessage, "/tf", 100)
        static = node.create_publisher(TFMessage, "/tf_static", LATCHED)
        static.publish(self._message(self.poses.static_transforms(), 0))

    def _message(self, transforms, ns: int):
        msg = self.TFMessage()
        for t in transforms:
            ts = self.TransformStamped()
            ts.header.stamp, ts.header.frame_id, ts.child_frame_id = to_stamp(ns), t.parent, t.child
            (ts.transform.translation.x, ts.transform.translation.y, ts.transform.translation.z) = t.translation
            r = ts.transform.rotation
            r.x, r.y, r.z, r.w = t.rotation
            msg.transforms.append(ts)
        return msg

    def publish_tf(self, q, ns: int) -> None:
        """/tf at q, stamped ``ns`` (when tf2_msgs is installed)."""
        if self.pub_tf is not None:
            self.full_q[self.slots] = q
            self.pub_tf.publish(self._message(self.poses.moving_transforms(self.full_q), ns))

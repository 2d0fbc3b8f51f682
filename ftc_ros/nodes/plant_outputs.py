"""What the plant node publishes: /clock, /joint_states (the encoders' view) beside
/plant/true_joint_states (the truth, when an encoder model is on), /fault_status, and through
:class:`~ftc_ros.nodes.description.RobotDescription` /robot_description and /tf. States go out as CDR
bytes built by :class:`~ftc_ros.wire.cdr.JointStateEncoder` (the 1 kHz loop cannot spare rclpy's
per-element checks)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from ..run.plant_report import Report
from ..run.timeline import Timeline
from ..wire.cdr import JointStateEncoder
from .common import STATE_QOS, to_stamp
from .description import RobotDescription


class PlantOutputs:
    """The plant's publishers, for the arm of ``urdf`` with joints ``names``."""

    def __init__(self, node: Node, urdf: Path, names: list[str], timeline: Timeline):
        self.hardware_id, self.timeline = urdf.stem, timeline
        self.clock_msg, self.encoder = ClockMsg(), JointStateEncoder(names)
        self.clock = node.create_publisher(ClockMsg, "/clock", STATE_QOS)
        self.states = node.create_publisher(JointState, "/joint_states", STATE_QOS)
        self.truth = node.create_publisher(JointState, "/plant/true_joint_states", STATE_QOS)
        self.status = node.create_publisher(DiagnosticArray, "/fault_status", STATE_QOS)
        self.description = RobotDescription(node, urdf, names)   # /robot_description (latched), /tf_static

    def subscribers(self) -> int:
        """The subscriptions /joint_states has now."""
        return self.states.get_subscription_count()

    def state(self, ns: int, q: np.ndarray, qd: np.ndarray, effort: list[float],
              seen: tuple[np.ndarray, np.ndarray] | None, with_clock: bool) -> None:
        """The state stamped ``ns``: the encoders' view ``seen`` on /joint_states (the truth where it is None),
        the truth beside it on /plant/true_joint_states, and with ``with_clock`` /clock and /tf at q."""
        truth = self.encoder.encode(ns, q.tolist(), qd.tolist(), effort)
        view = truth if seen is None else self.encoder.encode(ns, seen[0].tolist(), seen[1].tolist(), effort)
        self.timeline.mark("p_pub0")
        self.states.publish(view)   # the state first: it is on the controller's critical path
        self.timeline.mark("p_pub1")
        if seen is not None:
            self.truth.publish(truth)
        if with_clock:
            self.clock_msg.clock = to_stamp(ns)
            self.clock.publish(self.clock_msg)
            self.description.publish_tf(q, ns)   # /tf at the clock's rate, off the critical path

    def diagnostics(self, ns: int, reports: dict[str, Report]) -> None:
        """/fault_status stamped ``ns``: one status per report (by name), the robot's URDF naming the hardware."""
        arr = DiagnosticArray()
        arr.header.stamp = to_stamp(ns)
        arr.status = [DiagnosticStatus(name=name, hardware_id=self.hardware_id, message=r.message,
                                       level=getattr(DiagnosticStatus, r.level),
                                       values=[KeyValue(key=k, value=v) for k, v in r.values])
                      for name, r in reports.items()]
        self.status.publish(arr)

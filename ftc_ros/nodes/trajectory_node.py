"""trajectory_node: publishes the reference (Eq. 45 by default) on ``/reference`` ahead of sim time.

Each JointTrajectory holds the exact samples q_d, q_d_dot, q_d_ddot at the control instants
t_k = k Ts of a window [t0, t0 + horizon] (header.stamp = t0, time_from_start = t_k - t0).
A new window is sent whenever sim time (``/clock``) passes the middle of the last one, so the
controller always holds at least horizon / 2 of reference ahead of the state.
"""

from __future__ import annotations

import sys

import numpy as np
from builtin_interfaces.msg import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ..arm.model import RobotModel
from ..arm.resources import robot_urdf
from ..arm.trajectory import window_periods
from ..params.objects import trajectory_from_params
from ..params.schema import TRAJECTORY_RULES, check_trajectory, node_params, trajectory_defaults
from ..rules import check
from ..wire.timebase import ns_to_seconds, ns_to_stamp, seconds_to_ns
from .common import (
    CLOCK_QOS,
    REFERENCE_QOS,
    RunEndWatch,
    declare_all,
    destroyed_if_refused,
    from_stamp,
    merged_with,
    node_main,
    to_stamp,
)


def trajectory_docs() -> dict[str, str]:
    return node_params("trajectory").docs()


class TrajectoryNode(Node):
    """The /trajectory node."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("trajectory", **kwargs)   # NodeOptions: context, parameter_overrides, ...
        self.defaults = trajectory_defaults()
        declare_all(self, self.defaults, tuple(self.defaults), trajectory_docs())
        flat = merged_with(self, self.defaults, [])
        check(TRAJECTORY_RULES, flat)
        self.names = RobotModel(robot_urdf(flat["robot_description_file"])).joint_names
        check_trajectory(flat, len(self.names))
        self.trajectory = trajectory_from_params(flat, len(self.names))
        self.period_ns = seconds_to_ns(flat["control_period"])
        self.window = window_periods(flat["horizon"], flat["control_period"])
        self.next_k = 0  # first sample index not yet published
        self.pub = self.create_publisher(JointTrajectory, "/reference", REFERENCE_QOS)
        self.create_subscription(ClockMsg, "/clock", self.on_clock, CLOCK_QOS)
        self.run_end = RunEndWatch(self)
        self.publish_window()

    def on_clock(self, msg: ClockMsg) -> None:
        """Send the next window whenever sim time passes the middle of the last one (a clock that went back
        more than two windows, a replay or restart, starts over from there)."""
        k_now = from_stamp(msg.clock) // self.period_ns
        # Time went backwards (a replay or restart): start over. Going forward, the clock is never more
        # than 1.5 windows behind next_k (the last window starts at next_k - window and was sent when
        # the clock passed its start minus half a window).
        if k_now < self.next_k - 2 * self.window:
            self.next_k = k_now
        while k_now >= self.next_k - self.window // 2:
            self.publish_window()

    def publish_window(self) -> None:
        """One /reference window: ``horizon`` of exact Eq. 45 samples at the control instants, sent ahead of sim
        time."""
        k0 = self.next_k
        base_ns = k0 * self.period_ns
        msg = JointTrajectory()
        msg.header.stamp = to_stamp(base_ns)
        msg.joint_names = self.names
        q, qd, qdd = self.trajectory.samples(np.array([ns_to_seconds((k0 + i) * self.period_ns)
                                                       for i in range(self.window + 1)]))
        for i in range(self.window + 1):
            sec, nanosec = ns_to_stamp(i * self.period_ns)
            msg.points.append(JointTrajectoryPoint(
                positions=q[i].tolist(), velocities=qd[i].tolist(), accelerations=qdd[i].tolist(),
                time_from_start=Duration(sec=sec, nanosec=nanosec)))
        self.pub.publish(msg)
        self.next_k = k0 + self.window


def main(argv: list[str] | None = None) -> int:
    return node_main("trajectory_node", __doc__, trajectory_defaults, TrajectoryNode, argv, docs=trajectory_docs())


if __name__ == "__main__":
    sys.exit(main())

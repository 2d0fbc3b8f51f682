"""link_node: a lossy link between plant and controller (:mod:`ftc_ros.run.link`).

Relays ``/joint_states`` -> ``/link/joint_states`` and ``/link/joint_commands`` -> ``/joint_commands``;
start the controller with ``-r /joint_states:=/link/joint_states -r /joint_commands:=/link/joint_commands``
and neither side changes. In lockstep the delays count in control periods and the result equals
``ftc-ros simulate`` with the same ``link.*``; in real time they are seconds, with jitter,
duplication and reordering. The recorder keeps the plant's own /joint_states: the truth.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState

from ..params.link import check_link
from ..params.schema import link_defaults, node_params
from ..run.link import LockstepLink, RealtimeLink
from ..wire.cdr import CdrError, parse_joint_state
from .common import (
    COMMAND_QOS,
    STATE_QOS,
    declare_all,
    destroyed_if_refused,
    handle_parameter_changes,
    merged_with,
    node_main,
    to_stamp,
)


class LinkNode(Node):
    """The /link node."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("link", **kwargs)   # NodeOptions: context, parameter_overrides, ...
        self.defaults = link_defaults()
        declare_all(self, self.defaults, ("control_period", "link.mode"), node_params("link").docs())
        flat = merged_with(self, self.defaults, [])
        self.p = check_link(flat)
        self.period_ns = int(round(float(flat["control_period"]) * 1e9))
        self.lockstep = self.p["link.mode"] == "lockstep"
        self.link = self._lockstep_link(self.p)
        self.names: list[str] | None = None
        self.pub_state = self.create_publisher(JointState, "/link/joint_states", STATE_QOS)
        self.pub_cmd = self.create_publisher(JointState, "/joint_commands", STATE_QOS)
        self.create_subscription(JointState, "/joint_states", self.on_state, COMMAND_QOS, raw=True)
        self.create_subscription(JointState, "/link/joint_commands", self.on_command, COMMAND_QOS, raw=True)
        self.realtime = RealtimeLink(self.p, np.random.default_rng(self.p["link.seed"]), time.monotonic)
        if not self.lockstep:
            self.create_timer(0.0005, self.release, clock=Clock(clock_type=ClockType.STEADY_TIME))
        handle_parameter_changes(self, self.defaults, lambda flat, _names: check_link(flat), self.apply_change)
        self.get_logger().info(f"link ({self.p['link.mode']}): {self.describe()}")

    @staticmethod
    def _lockstep_link(p) -> LockstepLink:
        return LockstepLink(p["link.state_delay_periods"], p["link.command_delay_periods"], float(p["link.state_drop"]),
                            float(p["link.command_drop"]), p["link.seed"])

    def describe(self) -> str:
        """One line on the link's settings for the log."""
        if self.lockstep:
            p = self.p
            return (f"states {p['link.state_delay_periods']} periods late, {p['link.state_drop']:g} lost; "
                    f"commands {p['link.command_delay_periods']} periods late, {p['link.command_drop']:g} lost")
        return (f"states {self.p['link.state_delay'] * 1e3:g} ms, commands {self.p['link.command_delay'] * 1e3:g} ms, "
                f"jitter {self.p['link.jitter'] * 1e3:g} ms, drop {self.p['link.state_drop']:g}/"
                f"{self.p['link.command_drop']:g}, duplicate {self.p['link.duplicate']:g}, "
                f"reorder {self.p['link.reorder']:g}")

    def _message(self, view, position=None, velocity=None, effort=None) -> JointState:
        msg = JointState(name=list(view.name))
        msg.header.stamp, msg.header.frame_id = to_stamp(view.stamp_ns), view.frame_id
        msg.position = (view.position if position is None else position).tolist()
        msg.velocity = (view.velocity if velocity is None else velocity).tolist()
        msg.effort = (view.effort if effort is None else effort).tolist()
        return msg

    def _parse(self, data: bytes, topic: str):
        """The message, or None (said, at most every 2 s) when it is not a JointState."""
        try:
            return parse_joint_state(data)
        except CdrError as exc:
            self.get_logger().warning(f"ignored {topic}: {exc}", throttle_duration_sec=2.0)
            return None

    def on_state(self, data: bytes) -> None:
        """A plant state into the link (lockstep: delayed and lost in periods; realtime: scheduled)."""
        if (view := self._parse(data, "/joint_states")) is None:
            return
        if self.lockstep:
            k = int(round(view.stamp_ns / self.period_ns))
            q, qd = self.link.state(k, view.position, view.velocity)
            self.pub_state.publish(self._message(view, q, qd))
        else:
            self.schedule("state", self.pub_state, self._message(view), self.p["link.state_delay"],
                          self.p["link.state_drop"])

    def on_command(self, data: bytes) -> None:
        """A controller command into the link, towards the plant."""
        if (view := self._parse(data, "/link/joint_commands")) is None:
            return
        if self.lockstep:
            k = int(round(view.stamp_ns / self.period_ns))
            self.pub_cmd.publish(self._message(view, effort=self.link.command(k, view.effort)))
        else:
            self.schedule("command", self.pub_cmd, self._message(view), self.p["link.command_delay"],
                          self.p["link.command_drop"])

    # ----- real time ----------------------------------------------------------------------------
    def schedule(self, kind: str, pub, msg, delay: float, drop: float) -> None:
        """Into the realtime link (:class:`~ftc_ros.run.link.RealtimeLink`): lost, delayed, duplicated, reordered."""
        self.realtime.offer(kind, (pub, msg), delay, drop)

    def release(self) -> None:
        """Realtime: publish every held message whose delay has passed (the link's draws decided it when it came in)."""
        for pub, msg in self.realtime.due():
            pub.publish(msg)

    def apply_change(self, flat: dict, names: set[str], p) -> None:
        """``link.*`` changed while running, checked (``check_link``): the lockstep link rebuilt when its
        delays, losses or seed change."""
        self.p = self.realtime.p = p
        if names & {"link.state_delay_periods", "link.command_delay_periods", "link.state_drop",
                    "link.command_drop", "link.seed"}:
            self.link = self._lockstep_link(p)
        self.get_logger().info(f"link: {self.describe()}")


def main(argv: list[str] | None = None) -> int:
    return node_main("link_node", __doc__, link_defaults, LinkNode, argv, docs=node_params("link").docs())


if __name__ == "__main__":
    sys.exit(main())

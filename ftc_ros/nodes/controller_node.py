"""controller_node: one of the four control laws, chosen by ``control_law``, on sim time.

Subscribes ``/joint_states`` and ``/reference``; publishes ``/joint_commands`` stamped with the
stamp of the state it answers, and the law's internal signals on ``/controller/<signal>``
(sensor_msgs/JointState, stamped like the command; see the README). Without a reference sample
for a state's exact time the controller does not act: it waits (lockstep) and warns.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Header
from trajectory_msgs.msg import JointTrajectory

from ..cdr import CdrError, JointStateView, parse_joint_state, parse_joint_trajectory
from ..detection import detector_for
from ..laws import gains_for, law_class
from ..laws.switching import LawSwitcher
from ..messages import ReferenceBook, order_by_name
from ..model import RobotModel
from ..node_params import CONTROLLER_READ_ONLY, controller_defaults, node_params
from ..params import CONTROLLER_RULES, check, check_controller
from ..resources import robot_urdf
from ..scenario import events_from_params
from ..timebase import ns_to_seconds
from ..topics import SIGNAL_TOPICS
from .common import (
    LATEST_QOS,
    REFERENCE_QOS,
    STATE_QOS,
    EventPlayer,
    accept,
    declare_all,
    merged_with,
    node_main,
    refuse,
    set_thread_priority,
    to_stamp,
)

WARN_EVERY_S = 2.0


def controller_docs() -> dict[str, str]:
    return node_params("controller").docs()


class ControllerNode(Node):
    """The /controller node."""

    def __init__(self):
        super().__init__("controller")
        self.defaults = controller_defaults()
        declare_all(self, self.defaults, CONTROLLER_READ_ONLY,
                    controller_docs())
        flat = merged_with(self, self.defaults, [])
        check(CONTROLLER_RULES, flat)
        self.model = RobotModel(robot_urdf(flat["robot_description_file"]))
        check_controller(flat, self.model.n)
        events_from_params(flat, self.model, "/controller")   # a bad schedule: refused at start
        self.events = EventPlayer(self, flat["events"])
        self.names = self.model.joint_names
        self.max_effort = flat["max_effort"]
        self.refused_outputs = 0
        self.priority = int(flat["thread_priority"])   # taken once the plant is seen running realtime
        self.ts = float(flat["control_period"])
        self.switcher = LawSwitcher(self.build_law(flat["control_law"], flat), flat["switch_blend_time"])
        self.publish_signals, self.decimation = flat["publish_signals"], max(1, int(flat["signal_decimation"]))
        self.reference = ReferenceBook(self.names)
        self.pending: JointStateView | None = None
        self.answered: tuple[int, np.ndarray] | None = None
        self.steps = 0
        self.last_warn = 0.0
        self.pub_cmd = self.create_publisher(JointState, "/joint_commands", STATE_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/controller/diagnostics", STATE_QOS)
        self.flat, self.detector, self.last_stamp = flat, None, 0
        # diagnostics as diagnostic_updater publishes them: on a change, and at 1 Hz of wall time
        self.create_timer(1.0, lambda: self.detector and self.detector[2] is not None and
                          self.publish_detections(self.last_stamp, self.detector[2]),
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        # header.frame_id names this sender: the plant follows one controller when several publish
        self.cmd_msg = JointState(name=self.names)
        self.cmd_msg.header.frame_id = f"{self.get_fully_qualified_name()}#{os.getpid()}"
        self.signal_pubs = {topic: self.create_publisher(JointState, f"/controller/{topic}", STATE_QOS)
                            for topic in SIGNAL_TOPICS.values()}   # all up front: a recorder sees them at once
        self.signal_msgs: dict[str, JointState] = {}
        self.create_subscription(JointState, "/joint_states", self.on_state_bytes, LATEST_QOS, raw=True)
        self.create_subscription(JointTrajectory, "/reference", self.on_reference, REFERENCE_QOS, raw=True)
        self.status_sub = self.create_subscription(DiagnosticArray, "/fault_status", self.on_plant_status, 10)
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.get_logger().info(f"control law {self.switcher.active.name} ({self.switcher.active.equations}), "
                               f"joints {self.names}, Ts = {self.ts} s")

    def on_plant_status(self, msg: DiagnosticArray) -> None:
        """SCHED_FIFO (``thread_priority``) once the plant says it runs ``realtime``: a lockstep loop
        runs free, and real-time priority there only starves the recorder and the command line."""
        for status in msg.status:
            mode = next((kv.value for kv in status.values if kv.key == "mode"), None)
            if status.name == "plant: run" and mode is not None:
                if mode == "realtime":
                    set_thread_priority(self, self.priority)
                self.destroy_subscription(self.status_sub)   # the plant's mode is read-only: once is enough
                return

    def build_law(self, name: str, flat: dict):
        return law_class(name)(self.model, gains_for(name, flat, self.model.n), self.ts)

    def warn_throttled(self, text: str) -> None:
        now = time.monotonic()
        if now - self.last_warn >= WARN_EVERY_S:
            self.last_warn = now
            self.get_logger().warning(text)

    # ----- reference ----------------------------------------------------------------------------
    def on_reference(self, data: bytes) -> None:
        """A /reference window (raw CDR: decoding 201 points as rclpy objects costs milliseconds,
        which the 1 kHz loop cannot spare)."""
        try:
            self.reference.add(parse_joint_trajectory(data))
        except (CdrError, ValueError) as exc:
            self.warn_throttled(f"ignored a /reference window: {exc}")
            return
        if self.pending is not None:
            pending, self.pending = self.pending, None
            self.on_state(pending)

    # ----- control ------------------------------------------------------------------------------
    def on_state_bytes(self, data: bytes) -> None:
        try:
            self.on_state(parse_joint_state(data))
        except CdrError as exc:
            self.warn_throttled(f"ignored /joint_states: {exc}")

    def on_state(self, msg: JointStateView) -> None:
        stamp = msg.stamp_ns
        if self.answered is not None and self.answered[0] == stamp:
            self.send_command(*self.answered)  # a re-sent state: answer again, do not step twice
            return
        q = order_by_name(msg.name, msg.position, self.names)
        qd = order_by_name(msg.name, msg.velocity, self.names)
        if q is None or qd is None or not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
            self.warn_throttled(f"ignored /joint_states: joints {msg.name} do not match {self.names} "
                                "or position/velocity are missing or non-finite")
            return
        ref = self.reference.at(stamp)
        if ref is None:
            self.pending = msg
            self.warn_throttled(f"no /reference sample for t={ns_to_seconds(stamp):.6f} s: not acting until one "
                                f"arrives (have {len(self.reference)} samples)")
            return
        self.events.play(stamp)   # the period's scheduled changes, before its command
        tau = self.switcher.step(ns_to_seconds(stamp), q, qd, ref)
        if not (np.all(np.isfinite(tau)) and np.all(np.abs(tau) <= self.max_effort)):
            self.refuse_output(stamp, tau)
            return
        self.send_command(stamp, tau)
        self.detect(stamp)
        self.answered = (stamp, tau)
        self.steps += 1
        if self.publish_signals and self.steps % self.decimation == 0:
            self.publish_law_signals(to_stamp(stamp))

    def detect(self, stamp: int) -> None:
        """Fault detection on the active law's estimate (:mod:`ftc_ros.detection`); a detection goes
        out on /controller/diagnostics at once."""
        law = self.switcher.active
        if self.detector is None or self.detector[0] != law.name:
            found = detector_for(law.signals(), self.names, self.flat)
            self.detector = (law.name, *found) if found else (law.name, None, None)
        _, signal, detector = self.detector
        self.last_stamp = stamp
        if detector is None:
            return
        for d in detector.update(ns_to_seconds(stamp), law.signals()[signal]):
            self.get_logger().warning(f"fault detected on {d['joint']} at t={d['t']:.3f} s ({d['source']} residual "
                                      f"{d['residual']:.3g} Nm > {detector.threshold:g} Nm for {detector.hold:g} s)")
            self.publish_detections(stamp, detector)

    def publish_detections(self, stamp: int, detector) -> None:
        status = DiagnosticStatus(name="controller: fault detection", hardware_id=self.switcher.active.name,
                                  level=DiagnosticStatus.WARN if detector.detections else DiagnosticStatus.OK)
        status.message = "; ".join(f"fault on {d['joint']} at t={d['t']:.3f} s ({d['source']})"
                                   for d in detector.detections) or "no fault detected"
        for i, d in enumerate(detector.detections):
            status.values += [KeyValue(key=f"detection{i}.{k}", value=f"{d[k]:.9g}" if isinstance(d[k], float)
                                       else str(d[k])) for k in ("joint", "t", "source", "residual")]
        self.pub_diag.publish(DiagnosticArray(header=Header(stamp=to_stamp(stamp)), status=[status]))

    def refuse_output(self, stamp: int, tau: np.ndarray) -> None:
        """The law's own torque is non-finite or beyond ``max_effort``: publish nothing (the plant's
        brake then holds the arm), say so; the law is reset so that it can start over."""
        self.refused_outputs += 1
        self.get_logger().error(
            f"t={ns_to_seconds(stamp):.6f} s: {self.switcher.active.name} computed {tau.tolist()} Nm "
            f"(non-finite or beyond max_effort = {self.max_effort:g} Nm): not published, law reset; "
            f"{self.refused_outputs} outputs refused so far", throttle_duration_sec=2.0)
        self.switcher.abort()

    def send_command(self, stamp: int, tau: np.ndarray) -> None:
        self.cmd_msg.header.stamp = to_stamp(stamp)
        self.cmd_msg.effort = tau.tolist()
        self.pub_cmd.publish(self.cmd_msg)

    def publish_law_signals(self, stamp) -> None:
        for key, value in self.switcher.active.signals().items():
            topic = SIGNAL_TOPICS.get(key)
            if topic is None:
                continue
            msg = self.signal_msgs.get(topic)
            if msg is None or len(msg.name) != np.size(value):
                names = ([f"{j}.w{k}" for j in self.names for k in range(value.shape[1])] if np.ndim(value) == 2
                         else self.names)
                msg = self.signal_msgs[topic] = JointState(name=names)
            msg.header.stamp = stamp
            msg.position = np.ravel(value).tolist()
            self.signal_pubs[topic].publish(msg)

    # ----- parameters ---------------------------------------------------------------------------
    def on_set_parameters(self, params):
        names = {p.name for p in params}
        flat = merged_with(self, self.defaults, params)
        try:
            check_controller(flat, self.model.n, names)
        except ValueError as exc:
            return refuse(str(exc))
        law_changed = flat["control_law"] != self.switcher.active.name
        self.max_effort = flat["max_effort"]
        self.flat = flat
        if law_changed or any(n.startswith("detection.") for n in names):
            self.detector = None   # a new law, or new thresholds: the diagnosis starts over
        self.publish_signals, self.decimation = flat["publish_signals"], int(flat["signal_decimation"])
        done = self.switcher.apply(flat, names, self.build_law)
        if done == "gains":
            self.get_logger().info(f"gains of {self.switcher.active.name} updated (state kept)")
        elif done == "switch":
            law = self.switcher.active
            self.get_logger().info(f"control law -> {law.name} ({law.equations}) from the next step, "
                                   f"blend {self.switcher.blend_time:g} s")
        return accept()


def main(argv: list[str] | None = None) -> int:
    return node_main("controller_node", __doc__, controller_defaults, ControllerNode, argv, docs=controller_docs())


if __name__ == "__main__":
    sys.exit(main())

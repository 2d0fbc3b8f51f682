"""controller_node: one of the four control laws, chosen by ``control_law``, on sim time.

Subscribes ``/joint_states`` (any joint order; joints it does not control are ignored, a state
lacking one of its joints is refused and counted on ``/controller/diagnostics``) and
``/reference``; publishes commands on ``command_interface``'s topic (``/joint_commands``, stamped
with the stamp of the state it answers; or ros2_control's ``/effort_controller/commands``,
``std_msgs/Float64MultiArray`` in the order of ``joints``) and the law's internal signals on
``/controller/<signal>`` (sensor_msgs/JointState, stamped like the state; see the README). Without a
reference sample for a state's exact time the controller does not act: it waits (lockstep) and warns.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.publisher import Publisher
from rclpy.subscription import Subscription
from rclpy.timer import Timer
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header
from trajectory_msgs.msg import JointTrajectory

from ..arm.model import RobotModel
from ..arm.resources import robot_urdf
from ..laws import gains_for, law_class
from ..params.schema import (
    CONTROLLER_READ_ONLY,
    CONTROLLER_RULES,
    check_controller,
    command_interface,
    controller_defaults,
    node_params,
)
from ..rules import check
from ..run.controller_run import ControllerRun
from ..run.scenario import events_from_params
from ..run.timeline import Timeline
from ..wire.cdr import CdrError, JointStateEncoder, JointStateView, parse_joint_state, parse_joint_trajectory
from ..wire.messages import missing_joints, order_by_name
from ..wire.topics import SIGNAL_TOPICS
from .common import (
    LATEST_QOS,
    REFERENCE_QOS,
    STATE_QOS,
    EventPlayer,
    RunEndWatch,
    declare_all,
    destroyed_if_refused,
    handle_parameter_changes,
    merged_with,
    node_main,
    set_thread_priority,
    to_stamp,
)

WARN_EVERY_S = 2.0


def controller_docs() -> dict[str, str]:
    return node_params("controller").docs()


class ControllerNode(LifecycleNode):
    """The /controller node, a managed (lifecycle) node as ros2_control's controllers are:
    unconfigured -> configure (model, law and parameters checked; a refusal leaves it unconfigured,
    the reason logged) -> inactive (subscribed, reading references, commanding nothing: the plant
    holds as it does without commands) -> activate (commands) -> deactivate (no command from the
    next state on) -> cleanup (back to unconfigured). ``autostart`` (default true) takes the first
    two transitions at start, so that a refusal is the start-up error it always was."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("controller", **kwargs)   # NodeOptions: context, parameter_overrides, ...
        self.defaults = controller_defaults()
        declare_all(self, self.defaults, CONTROLLER_READ_ONLY,
                    controller_docs())
        self.run: ControllerRun | None = None   # built at configure
        self.active, self.refusal, self.timeline = False, "", None
        self.made: list = []   # what configure created and cleanup destroys
        handle_parameter_changes(self, self.defaults, self.check_change, self.apply_change)
        if not self.get_parameter("autostart").value:
            self.get_logger().info("unconfigured (autostart false): no command before "
                                   "'ftc-ros lifecycle set /controller configure' and '... activate'")
            return
        if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
            raise ValueError(self.refusal)
        self.trigger_activate()

    # ----- lifecycle ----------------------------------------------------------------------------
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Everything checked and built from the parameters; a refusal is logged (under autostart,
        it is the start-up error) and leaves the node unconfigured."""
        try:
            self.configure(merged_with(self, self.defaults, []))
        except (ValueError, OSError, ParameterException) as exc:
            self.refusal = str(exc)
            self.release()
            if not self.get_parameter("autostart").value:
                self.get_logger().error(f"configure refused: {exc}")
            return TransitionCallbackReturn.FAILURE
        return super().on_configure(state)

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Commands from the next state on; a law reactivated starts afresh from the current
        parameters (its observer and integrators do not carry a stale state)."""
        if self.was_active:
            reference = self.run.reference
            self.run = ControllerRun(self.names, merged_with(self, self.defaults, []), self.build_law)
            self.run.reference = reference   # the windows already received still hold
        self.active = self.was_active = True
        self.get_logger().info(f"active: commanding with {self.run.law.name}")
        return super().on_activate(state)

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """No command from the next state on (the plant holds, as without a controller)."""
        self.active, self.pending = False, None
        self.get_logger().info("inactive: no commands")
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Back to unconfigured: the law, publishers, subscriptions and timer destroyed."""
        self.release()
        return super().on_cleanup(state)

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.active = False
        self.release()
        return super().on_shutdown(state)

    def destroy_node(self) -> None:
        """The node and its lifecycle state machine (rclpy 7.1 leaves the machine, and with it the rcl
        node, to the garbage collector: a node still on the graph after it was destroyed)."""
        machine = getattr(self, "_state_machine", None)
        super().destroy_node()
        if machine is not None:
            machine.destroy_when_not_in_use()

    def configure(self, flat: dict) -> None:
        """The checks and the parts of a configured controller (publishers, subscriptions, law)."""
        check(CONTROLLER_RULES, flat)
        self.model = RobotModel(robot_urdf(flat["robot_description_file"]))
        given = {name.partition(".")[0] for name, value in flat.items() if value != self.defaults.get(name)}
        check_controller(flat, self.model.n, joint_names=self.model.joint_names, laws=given)   # not others' defaults
        events_from_params(flat, self.model, "/controller")   # a bad schedule: refused at configure
        self.events = EventPlayer(self, flat["events"])
        self.names = self.model.joint_names
        self.priority = int(flat["thread_priority"])   # taken once the plant is seen running realtime
        self.ts = float(flat["control_period"])
        self.run = ControllerRun(self.names, flat, self.build_law)   # the law, its switch, guard, detection
        self.was_active = False
        self.pending: JointStateView | None = None
        self.last_warn = 0.0
        self.iface = command_interface(flat, self.names)
        self.states_refused, self.state_problem = 0, ""
        kind = JointState if self.iface.kind == "joint_state" else Float64MultiArray
        self.pub_cmd = self.create_lifecycle_publisher(kind, self.iface.topic, STATE_QOS)   # enabled when active
        self.array_msg = Float64MultiArray()
        self.pub_diag = self.create_publisher(DiagnosticArray, "/controller/diagnostics", STATE_QOS)
        self.last_stamp = 0
        # diagnostics as diagnostic_updater publishes them: on a change, and at 1 Hz of wall time
        timer = self.create_timer(1.0, self.publish_diagnosis, clock=Clock(clock_type=ClockType.STEADY_TIME))
        # header.frame_id names this sender: the plant follows one controller when several publish
        self.encoder = JointStateEncoder(self.names, f"{self.get_fully_qualified_name()}#{os.getpid()}")
        self.timeline = Timeline("controller")   # FTC_ROS_TIMELINE: where a lockstep step goes
        self.signal_pubs = {topic: self.create_publisher(JointState, f"/controller/{topic}", STATE_QOS)
                            for topic in SIGNAL_TOPICS.values()}   # all up front: a recorder sees them at once
        self.signal_msgs: dict[str, JointState] = {}
        subs = [self.create_subscription(JointState, "/joint_states", self.on_state_bytes, LATEST_QOS, raw=True),
                self.create_subscription(JointTrajectory, "/reference", self.on_reference, REFERENCE_QOS, raw=True)]
        self.mode_seen = False
        self.status_sub = self.create_subscription(DiagnosticArray, "/fault_status", self.on_plant_status, 10)
        self.run_end = RunEndWatch(self)
        self.made = [self.pub_diag, timer, *self.signal_pubs.values(), *subs, self.status_sub, self.run_end.sub]
        self.get_logger().info(f"control law {self.run.law.name} ({self.run.law.equations}), "
                               f"joints {self.names}, Ts = {self.ts} s, commands: {self.iface.kind} on "
                               f"{self.iface.topic}" + (f" in the order {list(self.iface.joints)}"
                                                        if self.iface.kind == "ros2_control" else ""))

    def release(self) -> None:
        """Destroy what :meth:`configure` made (nothing when it made nothing)."""
        for entity in self.made:
            destroy = {Publisher: self.destroy_publisher, Subscription: self.destroy_subscription,
                       Timer: self.destroy_timer}[type(entity)]
            destroy(entity)
        if getattr(self, "pub_cmd", None) is not None:
            self.destroy_lifecycle_publisher(self.pub_cmd)
            self.pub_cmd = None
        self.made, self.run, self.active = [], None, False

    def on_plant_status(self, msg: DiagnosticArray) -> None:
        """SCHED_FIFO (``thread_priority``) once the plant says it runs ``realtime``: a lockstep loop
        runs free, and real-time priority there only starves the recorder and the command line."""
        if self.mode_seen:   # the plant's mode is read-only: once is enough
            return
        for status in msg.status:
            mode = next((kv.value for kv in status.values if kv.key == "mode"), None)
            if status.name == "plant: run" and mode is not None:
                if mode == "realtime":
                    set_thread_priority(self, self.priority)
                self.mode_seen = True
                return

    def build_law(self, name: str, flat: dict):
        """A law from the parameters (``ControllerRun``'s factory): its gains checked, designed for
        ``control_period``."""
        return law_class(name)(self.model, gains_for(name, flat, self.model.n), self.ts)

    def warn_throttled(self, text: str) -> None:
        """A warning at most every 2 s of wall time (a 1 kHz loop must not flood the log)."""
        now = time.monotonic()
        if now - self.last_warn >= WARN_EVERY_S:
            self.last_warn = now
            self.get_logger().warning(text)

    # ----- reference ----------------------------------------------------------------------------
    def on_reference(self, data: bytes) -> None:
        """A /reference window (raw CDR: decoding 201 points as rclpy objects costs milliseconds,
        which the 1 kHz loop cannot spare)."""
        try:
            self.run.reference.add(parse_joint_trajectory(data))
        except (CdrError, ValueError) as exc:
            self.warn_throttled(f"ignored a /reference window: {exc}")
            return
        if self.pending is not None:
            pending, self.pending = self.pending, None
            self.on_state(pending)

    # ----- control ------------------------------------------------------------------------------
    def on_state_bytes(self, data: bytes) -> None:
        """A /joint_states message as raw CDR (decoded without rclpy's message objects); a malformed one is said
        and ignored."""
        self.timeline.mark("c_in")
        try:
            msg = parse_joint_state(data)
            self.timeline.mark("c_decoded")
            self.on_state(msg)
        except CdrError as exc:
            self.warn_throttled(f"ignored /joint_states: {exc}")

    def on_state(self, msg: JointStateView) -> None:
        """A state: its command from the run (:meth:`ControllerRun.update`), then the law's signals and
        any detection; a state without its reference waits for it."""
        if not self.active:   # inactive: no law step, no command
            return
        stamp = msg.stamp_ns
        if self.run.answered is not None and self.run.answered.stamp_ns == stamp:
            self.send_command(stamp, self.run.answered.tau)  # a re-sent state: answer again, do not step twice
            return
        q = order_by_name(msg.name, msg.position, self.names)
        qd = order_by_name(msg.name, msg.velocity, self.names)
        if q is None or qd is None or not (np.isfinite(q).all() and np.isfinite(qd).all()):
            self.refuse_state(msg)
            return
        self.timeline.mark("c_checked")
        ref = self.run.reference.at(stamp)   # looked up once: the run takes it as given
        if ref is None:
            self.pending = msg
            self.warn_throttled(self.run.update(stamp, q, qd).waiting)
            return
        self.events.play(stamp)   # the period's scheduled changes, before its command
        out = self.run.update(stamp, q, qd, ref)
        self.timeline.mark("c_law")
        if out.refused:
            self.get_logger().error(out.refused, throttle_duration_sec=2.0)
            return
        self.send_command(stamp, out.tau)
        self.last_stamp = stamp
        for d in out.detections:
            detector = self.run.diagnosis.detector
            self.get_logger().warning(f"fault detected on {d['joint']} at t={d['t']:.3f} s ({d['source']} residual "
                                      f"{d['residual']:.3g} Nm > {detector.threshold:g} Nm for {detector.hold:g} s)")
        if out.detections:
            self.publish_diagnosis()
        if out.signals_due:
            self.publish_law_signals(to_stamp(stamp))
        self.timeline.mark("c_out")

    def refuse_state(self, msg: JointStateView) -> None:
        """A state the controller cannot use: no command for it; counted, said on
        /controller/diagnostics (at once the first time, then at 1 Hz) and in the log."""
        lacking = missing_joints(msg.name, self.names)
        self.state_problem = (f"lacks joints {lacking} (it names {list(msg.name)})" if lacking else
                              f"position/velocity missing, of another length than name, or non-finite "
                              f"(joints {list(msg.name)})")
        self.states_refused += 1
        self.warn_throttled(f"refused /joint_states: {self.state_problem}; no command sent "
                            f"({self.states_refused} refused so far)")
        if self.states_refused == 1:
            self.publish_diagnosis()

    def publish_diagnosis(self) -> None:
        """/controller/diagnostics: the active law's detections (when it has a detector), and the
        states refused (when there were any)."""
        diagnosis = self.run.diagnosis
        if diagnosis is not None and diagnosis.detector is not None:
            self.publish_detections(self.last_stamp, diagnosis.detector)
        if self.states_refused:
            status = DiagnosticStatus(name="controller: joint states", level=DiagnosticStatus.WARN,
                                      hardware_id=self.run.law.name,
                                      message=f"{self.states_refused} states refused: {self.state_problem}")
            status.values = [KeyValue(key="refused", value=str(self.states_refused)),
                             KeyValue(key="last_problem", value=self.state_problem)]
            self.pub_diag.publish(DiagnosticArray(header=Header(stamp=to_stamp(self.last_stamp)), status=[status]))

    def publish_detections(self, stamp: int, detector) -> None:
        """/controller/diagnostics: one status, WARN with every detection (joint, time, source, residual), or OK."""
        status = DiagnosticStatus(name="controller: fault detection", hardware_id=self.run.law.name,
                                  level=DiagnosticStatus.WARN if detector.detections else DiagnosticStatus.OK)
        status.message = "; ".join(f"fault on {d['joint']} at t={d['t']:.3f} s ({d['source']})"
                                   for d in detector.detections) or "no fault detected"
        for i, d in enumerate(detector.detections):
            status.values += [KeyValue(key=f"detection{i}.{k}", value=f"{d[k]:.9g}" if isinstance(d[k], float)
                                       else str(d[k])) for k in ("joint", "t", "source", "residual")]
        self.pub_diag.publish(DiagnosticArray(header=Header(stamp=to_stamp(stamp)), status=[status]))

    def send_command(self, stamp: int, tau: np.ndarray) -> None:
        """The command for the state stamped ``stamp``, in the command interface's shape."""
        if self.iface.kind == "ros2_control":
            self.array_msg.data = self.iface.array(tau)
            self.pub_cmd.publish(self.array_msg)
            return
        data = self.encoder.encode(stamp, effort=tau.tolist())   # CDR bytes: no message object
        self.timeline.mark("c_pub0")
        self.pub_cmd.publish(data)
        self.timeline.mark("c_pub1")

    def publish_law_signals(self, stamp) -> None:
        """The law's internal signals on /controller/<topic>, stamped with the state's stamp (names
        ``<joint>.w<k>`` for the NN weights); only to the topics someone subscribes to."""
        for key, value in self.run.law.signals().items():
            topic = SIGNAL_TOPICS.get(key)
            if topic is None or self.signal_pubs[topic].get_subscription_count() == 0:
                continue   # nobody listens (no recorder, no live view): the message is not even built
            msg = self.signal_msgs.get(topic)
            if msg is None or len(msg.name) != np.size(value):
                names = ([f"{j}.w{k}" for j in self.names for k in range(value.shape[1])] if np.ndim(value) == 2
                         else self.names)
                msg = self.signal_msgs[topic] = JointState(name=names)
            msg.header.stamp = stamp
            msg.position = np.ravel(value).tolist()
            self.signal_pubs[topic].publish(msg)

    def close(self) -> None:
        """At the end: the timeline, when asked for (``FTC_ROS_TIMELINE``)."""
        if self.timeline is not None:
            self.timeline.save()

    # ----- parameters ---------------------------------------------------------------------------
    def check_change(self, flat: dict, names: set[str]) -> None:
        """``ros2 param set /controller ...``: every value checked (``params.check_controller``, the gains of
        inactive laws too); unconfigured, each value by its rule (the rest is checked at configure)."""
        if self.run is None:
            check(CONTROLLER_RULES, flat)
        else:
            check_controller(flat, self.model.n, names, self.names)

    def apply_change(self, flat: dict, names: set[str], _checked) -> None:
        """An accepted change, taken by the run (:meth:`ControllerRun.change`): a law switch is blended, a gain
        change keeps the law's state."""
        if self.run is None:
            return
        done = self.run.change(flat, names)
        if done == "gains":
            self.get_logger().info(f"gains of {self.run.law.name} updated (state kept)")
        elif done == "switch":
            law = self.run.law
            self.get_logger().info(f"control law -> {law.name} ({law.equations}) from the next step, "
                                   f"blend {self.run.switcher.blend_time:g} s")


def main(argv: list[str] | None = None) -> int:
    return node_main("controller_node", __doc__, controller_defaults, ControllerNode, argv, docs=controller_docs())


if __name__ == "__main__":
    sys.exit(main())

"""plant_node: the simulated arm (Pinocchio, Eq. 3), its uncertainty and faults; owns sim time.

Publishes /clock, /joint_states (effort = torque the actuators deliver after the fault) and
/fault_status; takes /joint_commands. The run itself (lockstep gate, realtime periods, brake,
command rules, summary) is the core's :class:`~ftc_ros.run.plant_run.PlantRun`, driven between messages
by a :mod:`~ftc_ros.run.plant_loop` (lockstep or realtime), what it says built by
:mod:`~ftc_ros.run.plant_report`; this node turns parameters and messages into their calls and their
answers into messages (:mod:`~ftc_ros.nodes.plant_outputs`). ``mode``: ``lockstep`` advances one control period
per command that answers the current state (deterministic, the numbers of ``ftc-ros simulate``);
``realtime`` advances on the wall clock and holds the latest command.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header

from ..params.schema import PLANT_READ_ONLY, PLANT_RULES, check_plant, command_interface, node_params, plant_defaults
from ..rules import check
from ..run.machine import measure_ceiling
from ..run.plant_loop import LockstepLoop, RealtimeLoop
from ..run.plant_report import change_lines, fault_report, node_summary, run_report, summary_line
from ..run.plant_run import LockstepGate, plant_run
from ..run.plant_watch import STATUS_PERIOD_S, STATUS_WALL_S, EncoderView, StatusPacer, Throttle, status_key
from ..run.scenario import Scenario, plant_change
from ..run.timeline import Timeline
from ..wire import jsonio
from ..wire.cdr import CdrError, parse_joint_state
from ..wire.messages import CommandError, command_from, command_from_array
from ..wire.timebase import seconds_to_ns
from ..wire.topics import RECORDER_PROGRESS
from .common import (
    COMMAND_QOS,
    PROGRESS_QOS,
    EventPlayer,
    declare_all,
    destroyed_if_refused,
    from_stamp,
    handle_parameter_changes,
    merged_with,
    node_main,
    publishers_of,
    set_thread_priority,
)
from .dds_probe import dds_hop_ms
from .plant_outputs import PlantOutputs

READ_ONLY = PLANT_READ_ONLY


def plant_docs() -> dict[str, str]:
    return node_params("plant").docs()


class PlantNode(Node):
    """The /plant node (a :class:`~ftc_ros.run.plant_loop.PlantPort` to its loop)."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("plant", **kwargs)   # NodeOptions: context, parameter_overrides, ...
        self.defaults = plant_defaults()
        declare_all(self, self.defaults, READ_ONLY, plant_docs())
        flat = merged_with(self, self.defaults, [])
        check(PLANT_RULES, flat)   # before anything is built from them: the refusal names the parameter
        self.scenario = Scenario.from_params(flat, event_node="/plant")
        self.names, p = self.scenario.model.joint_names, self.scenario.plant_params
        check_plant(flat, self.names)
        self.plant, period, lockstep = self.scenario.make_plant(), self.scenario.control_period, p.mode == "lockstep"
        self.run = plant_run(self.plant, p.mode, p.duration, p.realtime_policy, command_timeout=p.command_timeout,
                             safe=self.scenario.safe_range(), source_timeout=max(p.republish_period, p.command_timeout),
                             on_event=self.on_run_event)
        self.pacer, self.throttle = StatusPacer(max(1, int(round(STATUS_PERIOD_S / period)))), Throttle()
        self.encoders = EncoderView(self.scenario.sensor)
        self.clock_every = max(1, int(round(p.clock_period / period)))
        self.summary_path = Path(p.summary_file) if p.summary_file else None
        self.exit_code, self.published = 0, 0   # states sent, re-sends included
        self.command_publishers: list[str] = []
        self.publishers_seen: dict[str, list[str]] = {}
        self.ceiling = None
        self.timeline = Timeline("plant")   # FTC_ROS_TIMELINE: where a lockstep step goes
        self.out = PlantOutputs(self, self.scenario.model.urdf_path, self.names, self.timeline)
        self.iface = command_interface(flat, self.names)
        self.gate = (LockstepGate(p.wait_for_recorder, p.recorder_lead, p.max_real_time_factor, period)
                     if lockstep else None)
        loop_args = (self, p.wait_for_subscribers, self.iface.topic, self.timeline)
        self.loop = LockstepLoop(self.run, self.gate, *loop_args) if lockstep else RealtimeLoop(self.run, *loop_args)
        self.poll = self.loop.poll
        matched = SubscriptionEventCallbacks(matched=lambda _info: self.note_publishers())   # one owner, at once
        if self.iface.kind == "ros2_control":   # as a JointGroupEffortController takes them: no stamp
            self.create_subscription(Float64MultiArray, self.iface.topic, self.on_command_array, COMMAND_QOS,
                                     event_callbacks=matched)
        else:
            self.create_subscription(JointState, self.iface.topic, self.on_command, COMMAND_QOS, raw=True,
                                     event_callbacks=matched)
        self.create_subscription(Header, RECORDER_PROGRESS, lambda m: self.loop.acknowledged(from_stamp(m.stamp)),
                                 PROGRESS_QOS)
        handle_parameter_changes(self, self.defaults, self.check_change, self.apply_change)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.idle_timer = self.create_timer(p.republish_period, self.loop.tick, clock=steady)
        self.create_timer(STATUS_WALL_S, self.on_wall_second, clock=steady)
        if not lockstep:   # real-time priority in lockstep only starves the rest of the machine
            # the machine's ceiling at normal priority, before real-time priority is taken (a busy loop under
            # SCHED_FIFO would starve the rest of this machine for its 0.5 s)
            self.ceiling = self.check_machine() if p.machine_check else None
            set_thread_priority(self, p.thread_priority)
        on = {True: "on", False: "off"}
        self.get_logger().info(f"{p.mode} plant, joints {self.names}, Ts = {period} s, duration {p.duration} s, fault "
                               f"{on[bool(self.plant.faults)]}, uncertainty {on[self.plant.uncertainty is not None]}")
        self.events = EventPlayer(self, flat["events"])
        self.loop.start()

    @property
    def done(self) -> bool:
        """The run is over and, with a recorder in the lockstep gate, it has the last state (or 10 s
        of wall time have passed waiting for it)."""
        return self.loop.done()

    # ----- what the run says --------------------------------------------------------------------
    def on_run_event(self, level: str, text: str) -> None:
        """Log what the run says, each kind at most every 2 s (:class:`Throttle`); /fault_status follows at
        10 Hz at most, none lost."""
        now = time.monotonic()
        if self.throttle.allows(text, now):
            log = self.get_logger()
            if level == "error":   # one call site per severity (rclpy refuses a change of severity)
                log.error(text)
            elif level == "warning":
                log.warning(text)
            else:
                log.info(text)
        if self.pacer.at_event(now):
            self.publish_status_now()

    def check_machine(self):
        """Realtime: what this machine allows at the control period (:mod:`ftc_ros.run.machine`: a busy
        thread's lost periods, two DDS hops), said in one line before the run; the summary compares."""
        ceiling = measure_ceiling(self.scenario.control_period, lambda: dds_hop_ms(self.context.get_domain_id()))
        log = self.get_logger().info if ceiling.verdict() == "feasible" else self.get_logger().warning
        log(ceiling.line())
        return ceiling

    # ----- publishing -------------------------------------------------------------------------
    def subscriber_count(self) -> int:
        return self.out.subscribers()

    def publish_state(self, with_clock: bool = False) -> None:
        """The state (and, every ``clock_period`` or when asked, /clock: a re-sent state carries it,
        so that a node that joins during a hold learns the time). The period's scheduled changes
        (``events``) act first: the encoders measure this state with them."""
        plant, ns = self.plant, self.plant.time_ns
        self.events.play(ns)
        seen = None if self.encoders.sensor is None else self.encoders.read(plant)
        self.out.state(ns, plant.q, plant.qd, self.run.delivered().tolist(), seen,
                       with_clock or plant.k % self.clock_every == 0 or self.run.done)
        self.run.note_sent(ns)
        self.published += 1
        if self.pacer.at_step(plant.k, status_key(plant, self.run)):
            self.publish_status_now()

    def publish_status_now(self) -> None:
        """/fault_status: ``plant: actuator fault`` and ``plant: run`` (:mod:`~ftc_ros.run.plant_report`)."""
        self.pacer.sent(time.monotonic())
        rows = self.plant.faults.status(self.plant.time)
        self.out.diagnostics(self.plant.time_ns, {
            "plant: actuator fault": fault_report(rows, self.names, self.plant.uncertainty is not None),
            "plant: run": run_report(self.summary(), self.iface.topic, self.command_publishers, self.run.holding)})

    def summary(self) -> dict:
        """The run summary (:func:`~ftc_ros.run.plant_report.node_summary`)."""
        return node_summary(self.run.summary(), self.gate.summary() if self.gate is not None else {},
                            self.published, self.names, self.iface.topic, self.command_publishers,
                            self.publishers_seen, self.ceiling)

    def write_summary(self) -> None:
        """The run summary as JSON (atomically replaced): what tools read instead of log text."""
        if self.summary_path is None:
            return
        tmp = self.summary_path.with_name(self.summary_path.name + ".tmp")
        try:
            tmp.write_text(jsonio.dumps(self.summary()))
            os.replace(tmp, self.summary_path)
        except OSError as exc:
            self.on_run_event("error", f"cannot write summary_file {self.summary_path}: {exc}")

    def finish(self) -> None:
        """At ``duration``: the run summary in the log, the final /fault_status and ``summary_file``."""
        self.note_publishers()
        self.get_logger().info(summary_line(self.summary()))
        self.publish_status_now()
        self.write_summary()

    # ----- commands ---------------------------------------------------------------------------
    def on_command(self, data: bytes) -> None:
        """A /joint_commands message: decoded and checked (``command_from``: names, finite efforts), then
        given to the loop, whose run's rules (stamps, sources) decide whether it steps the plant."""
        self.timeline.mark("p_in")
        if self.run.done:
            return
        try:
            msg = parse_joint_state(data)
            self.timeline.mark("p_decoded")
            cmd = command_from(msg.stamp_ns, msg.name, msg.effort, self.names, msg.frame_id)
        except (CdrError, CommandError) as exc:
            return self.loop.refused(f"refused /joint_commands: {exc}")
        self.loop.command(cmd)

    def on_command_array(self, msg: Float64MultiArray) -> None:
        """A ros2_control command (``Float64MultiArray`` in the order of ``joints``): checked
        (``command_from_array``: length, finite values), then the answer to the newest state (realtime only:
        it carries no stamp)."""
        if self.run.done:
            return
        try:
            cmd = command_from_array(msg.data, self.iface.joints, self.names)
        except CommandError as exc:
            return self.loop.refused(f"refused {self.iface.topic}: {exc}")
        self.loop.command(cmd)

    # ----- the graph ----------------------------------------------------------------------------
    def on_wall_second(self) -> None:
        """Once a wall second: /fault_status (also while held), the publishers of commands, the loop's own
        (realtime: its lateness), the summary."""
        self.note_publishers()
        self.loop.second()
        if self.pacer.at_second(time.monotonic()):
            self.publish_status_now()
        self.write_summary()

    def note_publishers(self) -> None:
        """The publishers of commands and states now, and the most seen at once during the run (more
        than one is another graph's, or an intruder: the run's summary says so)."""
        self.command_publishers = publishers_of(self, self.iface.topic)   # a killed one stays a few s (DDS lease)
        self.run.contest(self.command_publishers)
        for topic, now in ((self.iface.topic, self.command_publishers),
                           ("/joint_states", publishers_of(self, "/joint_states"))):
            if len(now) > len(self.publishers_seen.get(topic, ())):
                self.publishers_seen[topic] = now

    # ----- parameters -------------------------------------------------------------------------
    def check_change(self, flat: dict, names: set[str]):
        """``ros2 param set /plant ...``, checked by the rules (``params.check_plant``) as a whole change set
        (:func:`~ftc_ros.run.scenario.plant_change`): a refusal leaves the plant untouched and says why."""
        return plant_change(flat, names, self.scenario.model, self.plant.time)

    def apply_change(self, flat: dict, names: set[str], change) -> None:
        """An accepted change, acting from the next period: the plant's models, then the run's settings."""
        sensor = change.apply(self.plant, self.encoders.sensor, self.run)
        if any(n.startswith("sensor.") for n in names):
            self.encoders = EncoderView(sensor)
        if any(n.startswith(("fault.", "fault2.", "uncertainty.")) for n in names):
            self.pacer.forget()
        for line in change_lines(names, change, self.encoders.sensor is not None, self.names, self.plant.time):
            self.get_logger().info(line)
        for name in names & self.RUN_SETTINGS.keys():
            self.RUN_SETTINGS[name](self, flat[name])
        if "max_real_time_factor" in names and self.gate is not None:
            self.gate.set_pace(flat["max_real_time_factor"], self.plant.k, time.monotonic())
            self.get_logger().info(f"pace at t={self.plant.time:g} s: "
                                   f"{flat['max_real_time_factor'] or 'as fast as possible'}x real time")

    #: The run's settings a change sets, by name (the rest act through the scenario's change).
    RUN_SETTINGS = {
        "duration": lambda self, v: self.run.set_duration(v),
        "command_timeout": lambda self, v: setattr(self.run, "command_timeout", v),
        "republish_period": lambda self, v: setattr(self.idle_timer, "timer_period_ns", seconds_to_ns(v)),
        "wait_for_subscribers": lambda self, v: setattr(self.loop, "wait_for", int(v)),
        "clock_period": lambda self, v: setattr(self, "clock_every",
                                                max(1, int(round(v / self.scenario.control_period))))}

    def close(self) -> None:
        """Write the final summary (and the timeline, when asked for); give reliable publishers a moment to
        deliver the last samples."""
        self.timeline.save()
        self.write_summary()
        time.sleep(0.2)


def main(argv: list[str] | None = None) -> int:
    return node_main("plant_node", __doc__, plant_defaults, PlantNode, argv, docs=plant_docs())


if __name__ == "__main__":
    sys.exit(main())

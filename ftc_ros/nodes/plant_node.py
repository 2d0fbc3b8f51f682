"""plant_node: the simulated arm (Pinocchio, Eq. 3), its uncertainty and faults; owns sim time.

Publishes /clock, /joint_states (effort = torque the actuators deliver after the fault) and
/fault_status; takes /joint_commands. The run itself (lockstep gate, realtime periods, brake,
command rules, summary) is the core's :class:`~ftc_ros.run.plant_run.PlantRun`; this node wires it
to messages, parameters and diagnostics. ``mode``: ``lockstep`` advances one control period per
command that answers the current state (deterministic, the numbers of ``ftc-ros simulate``);
``realtime`` advances on the wall clock and holds the latest command.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import NamedTuple

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header

from ..params.schema import PLANT_READ_ONLY, PLANT_RULES, check_plant, command_interface, node_params, plant_defaults
from ..rules import check
from ..run.machine import measure_ceiling
from ..run.plant_report import Report, fault_report, run_report
from ..run.plant_run import LockstepGate, Phase, PlantRun
from ..run.scenario import Scenario, plant_change
from ..run.timeline import Timeline
from ..wire import jsonio
from ..wire.cdr import CdrError, JointStateEncoder, parse_joint_state
from ..wire.messages import CommandError, command_from, command_from_array
from ..wire.timebase import seconds_to_ns
from ..wire.topics import RECORDER_PROGRESS
from .common import (
    COMMAND_QOS,
    PROGRESS_QOS,
    STATE_QOS,
    EventPlayer,
    dds_hop_ms,
    declare_all,
    destroyed_if_refused,
    from_stamp,
    handle_parameter_changes,
    merged_with,
    node_main,
    set_thread_priority,
    to_stamp,
)
from .description import RobotDescription

READ_ONLY = PLANT_READ_ONLY
STATUS_PERIOD_S = 0.1   # /fault_status at least at 10 Hz of sim time ...
STATUS_WALL_S = 1.0     # ... and at 1 Hz of wall time (a held plant's sim time stands still)
WARN_EVERY_S = 2.0
STALL_TICKS = 5         # lockstep: idle periods (republish_period each) without an answer before a stall is said


class Measured(NamedTuple):
    """What the encoders reported for sample ``k`` (a re-sent state measures nothing new)."""

    k: int
    q: np.ndarray | None
    qd: np.ndarray | None


NOT_MEASURED = Measured(-1, None, None)


def plant_docs() -> dict[str, str]:
    return node_params("plant").docs()


class PlantNode(Node):
    """The /plant node."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("plant", **kwargs)   # NodeOptions: context, parameter_overrides, ...
        self.defaults = plant_defaults()
        declare_all(self, self.defaults, READ_ONLY, plant_docs())
        flat = merged_with(self, self.defaults, [])
        check(PLANT_RULES, flat)   # before anything is built from them: the refusal names the parameter
        self.scenario = Scenario.from_params(flat, event_node="/plant")
        self.names = self.scenario.model.joint_names
        check_plant(flat, self.names)
        self.plant = self.scenario.make_plant()
        self.mode = flat["mode"]
        self.run = PlantRun(self.plant, self.mode, flat["duration"], flat["command_timeout"],
                            self.scenario.safe_range(),
                            source_timeout=max(flat["republish_period"], flat["command_timeout"]),
                            on_event=self.on_run_event, policy=flat["realtime_policy"])
        self.status_every = max(1, int(round(STATUS_PERIOD_S / self.scenario.control_period)))
        self.clock_every = max(1, int(round(flat["clock_period"] / self.scenario.control_period)))
        self.wait_for = int(flat["wait_for_subscribers"])
        self.summary_path = Path(flat["summary_file"]) if flat["summary_file"] else None
        self.exit_code = 0
        self.published = 0   # /joint_states messages sent, re-sends included
        self.published_first = False
        self.k_at_idle = -1
        self.idle_ticks = 0   # idle periods in a row without a step
        self.last_status_key = None
        self.last_status_wall = 0.0
        self.status_dirty = False
        self.last_warn: dict[str, float] = {}
        self.final_wait: float | None = None
        self.deferred = False   # lockstep: a stepped state not yet published (recorder behind, or the pace)
        self.command_publishers: list[str] = []
        self.publishers_seen: dict[str, list[str]] = {}

        self.clock_msg, self.encoder = ClockMsg(), JointStateEncoder(self.names)   # states go out as CDR bytes
        self.timeline = Timeline("plant")   # FTC_ROS_TIMELINE: where a lockstep step goes
        self.pub_clock = self.create_publisher(ClockMsg, "/clock", STATE_QOS)
        self.pub_state = self.create_publisher(JointState, "/joint_states", STATE_QOS)
        self.pub_true = self.create_publisher(JointState, "/plant/true_joint_states", STATE_QOS)
        self.sensor, self.measured = self.scenario.sensor, NOT_MEASURED
        self.pub_status = self.create_publisher(DiagnosticArray, "/fault_status", STATE_QOS)
        self.iface = command_interface(flat, self.names)
        matched = SubscriptionEventCallbacks(matched=lambda _info: self.note_publishers())   # one owner, at once
        if self.iface.kind == "ros2_control":   # as a JointGroupEffortController takes them: no stamp
            self.create_subscription(Float64MultiArray, self.iface.topic, self.on_command_array, COMMAND_QOS,
                                     event_callbacks=matched)
        else:
            self.create_subscription(JointState, self.iface.topic, self.on_command, COMMAND_QOS, raw=True,
                                     event_callbacks=matched)
        self.gate = LockstepGate(flat["wait_for_recorder"], flat["recorder_lead"], flat["max_real_time_factor"],
                                 self.scenario.control_period) if self.mode == "lockstep" else None
        self.create_subscription(Header, RECORDER_PROGRESS, self.on_recorder_progress, PROGRESS_QOS)
        handle_parameter_changes(self, self.defaults, self.check_change, self.apply_change)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.idle_timer = self.create_timer(flat["republish_period"], self.on_idle, clock=steady)
        self.create_timer(STATUS_WALL_S, self.on_wall_second, clock=steady)
        self.poll = self.realtime_poll if self.mode == "realtime" else self.lockstep_poll
        # the machine's ceiling at normal priority, before real-time priority is taken (a busy loop under
        # SCHED_FIFO would starve the rest of this machine for its 0.5 s)
        self.ceiling = self.check_machine() if self.mode == "realtime" and flat["machine_check"] else None
        if self.mode == "realtime":   # lockstep runs free: real-time priority there only starves the rest
            set_thread_priority(self, flat["thread_priority"])
        self.misses_at_second = (0, 0)
        self.get_logger().info(
            f"{self.mode} plant, joints {self.names}, Ts = {self.scenario.control_period} s, "
            f"duration {flat['duration']} s, fault {'on' if self.plant.faults else 'off'}, "
            f"uncertainty {'on' if self.plant.uncertainty is not None else 'off'}")
        self.description = RobotDescription(self, self.scenario.model.urdf_path, self.names)
        self.events = EventPlayer(self, flat["events"])
        self.try_first_publish()

    @property
    def done(self) -> bool:
        """The run is over and, with a recorder in the lockstep gate, it has the last state (or 10 s
        of wall time have passed waiting for it)."""
        if not self.run.done:
            return False
        gate = self.gate
        if gate is None or not gate.waits_for_recorder or gate.acked_k >= self.plant.k:
            return True
        if self.final_wait is None:
            self.final_wait = time.monotonic() + 10.0
        return time.monotonic() > self.final_wait

    # ----- events from the run ----------------------------------------------------------------
    def on_run_event(self, level: str, text: str) -> None:
        """Log what the run says, each kind of event at most every 2 s (a flapping brake is a line or
        two, not one per period); /fault_status follows at 10 Hz at most, none lost."""
        kind = text.split(" s: ", 1)[-1][:24]   # without the "t=... s: " prefix
        now = time.monotonic()
        if now - self.last_warn.get(kind, -1e9) >= WARN_EVERY_S:
            self.last_warn[kind] = now
            log = self.get_logger()
            if level == "error":   # one call site per severity (rclpy refuses a change of severity)
                log.error(text)
            elif level == "warning":
                log.warning(text)
            else:
                log.info(text)
        self.status_dirty = True
        if now - self.last_status_wall >= STATUS_PERIOD_S:
            self.publish_status_now()

    def check_machine(self):
        """Realtime: what this machine allows at the control period (:mod:`ftc_ros.run.machine`: a busy
        thread's lost periods, two DDS hops), said in one line before the run; the summary compares."""
        ceiling = measure_ceiling(self.scenario.control_period, lambda: dds_hop_ms(self.context.get_domain_id()))
        log = self.get_logger().info if ceiling.verdict() == "feasible" else self.get_logger().warning
        log(ceiling.line())
        return ceiling

    def warn_throttled(self, text: str) -> None:
        """A refused command, said as a run warning with the count of refusals so far."""
        self.on_run_event("warning", f"{text} (refused so far: {self.run.counts['refused']})")

    # ----- publishing -------------------------------------------------------------------------
    def try_first_publish(self) -> None:
        """Start the run: the first state goes out once /joint_states has ``wait_for_subscribers`` subscribers
        (the lockstep gate starts waiting for a recorder there is)."""
        if self.published_first or self.pub_state.get_subscription_count() < self.wait_for:
            return
        self.published_first = True
        self.note_publishers()
        if self.gate is not None:
            self.gate.start(time.monotonic(), self.count_publishers(RECORDER_PROGRESS) > 0)
        self.publish_state()

    def publish_state(self, with_clock: bool = False) -> None:
        """The state (and, every ``clock_period`` or when asked, /clock: a re-sent state carries it,
        so that a node that joins during a hold learns the time). The period's scheduled changes
        (``events``) act first: the encoders measure this state with them."""
        ns = self.plant.time_ns
        self.events.play(ns)
        effort, encode = self.run.delivered().tolist(), self.encoder.encode
        truth = encode(ns, self.plant.q.tolist(), self.plant.qd.tolist(), effort)
        if self.sensor is None:
            seen = truth
        else:   # the encoders' view to the controller, the truth beside it (a re-send measures nothing new)
            if self.measured.k != self.plant.k:
                self.measured = Measured(self.plant.k, *self.sensor.measure(self.plant.k, self.plant.time, self.plant.q,
                                                                     self.plant.qd))
            seen = encode(ns, self.measured.q.tolist(), self.measured.qd.tolist(), effort)
        self.timeline.mark("p_pub0")
        self.pub_state.publish(seen)   # the state first: it is on the controller's critical path
        self.timeline.mark("p_pub1")
        if self.sensor is not None:
            self.pub_true.publish(truth)
        self.run.note_sent(ns)
        self.published += 1
        if with_clock or self.plant.k % self.clock_every == 0 or self.run.done:
            self.clock_msg.clock = to_stamp(ns)
            self.pub_clock.publish(self.clock_msg)
            self.description.publish_tf(self.plant.q, ns)   # /tf at the clock's rate, off the critical path
        self.maybe_publish_status()

    def status_key(self):
        """What makes /fault_status change: the fault's state and the run's phase (a change publishes at once)."""
        t = self.plant.time   # evaluated every step: only the onsets, not the fault signals
        faults = self.plant.faults
        return (tuple(f.active(t) for f in (*faults.faults, *faults.locks)), self.run.phase, self.run.hold_reason,
                id(self.plant.faults), self.plant.uncertainty is None)

    def maybe_publish_status(self, force: bool = False) -> None:
        """/fault_status on a change of the fault or the run, and every 0.1 s of sim time."""
        key = self.status_key()
        if force or self.status_dirty or key != self.last_status_key or self.plant.k % self.status_every == 0:
            self.last_status_key = key
            self.publish_status_now()

    def publish_status_now(self) -> None:
        self.status_dirty, self.last_status_wall = False, time.monotonic()
        self.pub_status.publish(self.status_message())

    def status_message(self) -> DiagnosticArray:
        arr = DiagnosticArray()
        arr.header.stamp = to_stamp(self.plant.time_ns)
        arr.status = [self.fault_status(), self.run_status()]
        return arr

    def fault_status(self) -> DiagnosticStatus:
        """Status ``plant: actuator fault`` (:func:`~ftc_ros.run.plant_report.fault_report`)."""
        report = fault_report(self.plant.faults.status(self.plant.time), self.names, self.plant.uncertainty is not None)
        return self.diagnostic("plant: actuator fault", report)

    def run_status(self) -> DiagnosticStatus:
        """Status ``plant: run`` (:func:`~ftc_ros.run.plant_report.run_report`: the contract's keys)."""
        return self.diagnostic("plant: run", run_report(self.summary(), self.iface.topic, self.command_publishers,
                                                        self.run.holding))

    def diagnostic(self, name: str, report: Report) -> DiagnosticStatus:
        """A report as the message: the robot's URDF names the hardware."""
        return DiagnosticStatus(name=name, hardware_id=self.scenario.model.urdf_path.stem,
                                level=getattr(DiagnosticStatus, report.level), message=report.message,
                                values=[KeyValue(key=k, value=v) for k, v in report.values])

    def summary(self) -> dict:
        """The run summary (``summary_file``): the run's counters and timing, the publishers seen, the gate and
        the saturation."""
        gate = self.gate.summary() if self.gate is not None else {}
        out = {**self.run.summary(), **gate, "published_states": self.published, "joint_names": self.names,
               "command_publishers": self.command_publishers,
               "command_publishers_seen": self.publishers_seen.get(self.iface.topic, []),
               "state_publishers_seen": self.publishers_seen.get("/joint_states", [])}
        if getattr(self, "ceiling", None) is not None:   # the loop against what the machine allowed at start
            out["machine"] = self.ceiling.as_dict()
            late = out.get("late_fraction")
            out["on_time_vs_ceiling"] = (None if late is None or not self.ceiling.on_time_ceiling
                                         else (1.0 - late) / self.ceiling.on_time_ceiling)
        return out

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

    # ----- commands ---------------------------------------------------------------------------
    def on_command(self, data: bytes) -> None:
        """A /joint_commands message: decoded and checked (``command_from``: names, finite efforts), then
        offered to the run, whose rules (stamps, sources) decide whether it steps the plant."""
        mark = self.timeline.mark
        mark("p_in")
        if self.run.done:
            return
        try:
            msg = parse_joint_state(data)
            mark("p_decoded")
            cmd = command_from(msg.stamp_ns, msg.name, msg.effort, self.names, msg.frame_id)
        except (CdrError, CommandError) as exc:
            self.run.refuse()
            self.warn_throttled(f"refused /joint_commands: {exc}")
            return
        if self.mode == "lockstep" and not self.published_first:
            return
        mark("p_checked")
        if self.run.offer(cmd):
            mark("p_stepped")
            self.after_step()
            mark("p_out")

    def on_command_array(self, msg: Float64MultiArray) -> None:
        """A ros2_control command (``Float64MultiArray`` in the order of ``joints``): checked
        (``command_from_array``: length, finite values), then offered to the run as the answer to the
        newest state (realtime only: it carries no stamp)."""
        if self.run.done:
            return
        try:
            cmd = command_from_array(msg.data, self.iface.joints, self.names)
        except CommandError as exc:
            self.run.refuse()
            self.warn_throttled(f"refused {self.iface.topic}: {exc}")
            return
        self.run.offer(cmd)

    def after_step(self) -> None:
        """After a lockstep step: publish the new state, or hold it back while the recorder is behind or the pace
        says wait (:class:`LockstepGate`)."""
        if self.gate is not None and not self.run.done and self.gate.holds(self.plant.k, time.monotonic()):
            self.deferred = True   # published by release_deferred() once the recorder and the pace allow
            return
        self.publish_state()
        self.finish_if_done()

    def release_deferred(self) -> None:
        """Publish the state held back by the lockstep gate once the recorder has caught up and the
        pace allows it."""
        if self.deferred and not self.gate.holds(self.plant.k, time.monotonic()):
            self.deferred = False
            self.publish_state()

    def on_recorder_progress(self, msg: Header) -> None:
        """A recorder's acknowledgement: it has written every /joint_states up to this stamp."""
        if self.gate is not None:
            self.gate.acknowledged(from_stamp(msg.stamp))
            self.release_deferred()

    def lockstep_poll(self) -> float:
        """Between events: a state held back for the pace is due at a wall time; seconds to wait."""
        if self.gate is None or not self.deferred:
            return 0.1
        self.release_deferred()
        return self.gate.wait_s(self.plant.k, time.monotonic()) if self.deferred else 0.0

    def finish_if_done(self) -> None:
        """At ``duration``: the run summary in the log, the final /fault_status and ``summary_file``."""
        if self.run.done:
            self.note_publishers()
            s = self.summary()
            rate = f"{s['steps_per_s']:.1f}" if s["steps_per_s"] else "-"
            self.get_logger().info(f"run summary: {s['steps']} steps in {s['wall_s']:.3f} s wall ({rate} steps/s), "
                                   f"{s['published_states']} states published, {s['refused']} commands refused")
            self.maybe_publish_status(force=True)
            self.write_summary()

    # ----- timers -----------------------------------------------------------------------------
    def on_idle(self) -> None:
        """Wall-clock tick: start when subscribers are there, re-send an unanswered state."""
        if self.run.done:
            return
        if self.plant.k != self.k_at_idle:
            self.idle_ticks = 0
        if not self.published_first:
            self.try_first_publish()
        elif self.deferred:   # the gate holds the state: not a stall of the controller
            self.check_recorder_alive()
        elif self.mode == "lockstep" and self.plant.k == self.k_at_idle:
            # No answer for a whole idle period: re-send (a late, restarted or missed controller or
            # trajectory gets it). Only a silence of STALL_TICKS periods is a stall worth saying: on a
            # busy machine a controller that is alive can take a few hundred ms to answer.
            self.idle_ticks += 1
            stalled = "no command for the state"   # time stands still meanwhile
            if self.idle_ticks >= STALL_TICKS and (self.run.phase is Phase.RUNNING
                                                   or self.run.hold_reason.startswith(stalled)):
                self.run.hold(f"{stalled} at t={self.plant.time:g} s ({self.who_is_missing()})")
            self.publish_state(with_clock=True)
        elif self.mode == "realtime" and self.run.phase is Phase.WAITING:
            self.publish_state()
        self.k_at_idle = self.plant.k

    def check_recorder_alive(self) -> None:
        """A recorder the gate waits for that has left the graph is waited for no more (said once)."""
        if self.gate.waits_for_recorder and self.count_publishers(RECORDER_PROGRESS) == 0:
            self.gate.recorder_gone()
            self.on_run_event("warning", f"t={self.plant.time:g} s: the recorder left the graph; the lockstep loop "
                                         "no longer waits for it (its bag ends here)")
            self.release_deferred()

    def who_is_missing(self) -> str:
        """Why nobody answers, from the graph. A killed node stays in the graph until its DDS lease
        runs out (seconds), so the reason is refined while the stall lasts."""
        if self.count_publishers(self.iface.topic) == 0:
            return f"no publisher of {self.iface.topic}: controller gone?"
        if self.count_publishers("/reference") == 0:
            return "/reference has no publisher: trajectory gone? The controller waits for its reference"
        return "the controller is on the graph but has not answered: a busy machine, or it waits for its reference"

    def on_wall_second(self) -> None:
        """Once a wall second: /fault_status (also while held), the publishers of commands, the summary."""
        self.note_publishers()
        self.check_deadlines()
        if time.monotonic() - self.last_status_wall >= 0.5 * STATUS_WALL_S or self.status_dirty:
            self.publish_status_now()
        self.write_summary()

    def note_publishers(self) -> None:
        """The publishers of commands and states now, and the most seen at once during the run (more
        than one is another graph's, or an intruder: the run's summary says so)."""
        self.command_publishers = self.publishers_of(self.iface.topic)   # a killed one stays a few s (DDS lease)
        self.run.contest(self.command_publishers)
        for topic, now in ((self.iface.topic, self.command_publishers),
                           ("/joint_states", self.publishers_of("/joint_states"))):
            if len(now) > len(self.publishers_seen.get(topic, ())):
                self.publishers_seen[topic] = now

    def publishers_of(self, topic: str) -> list[str]:
        """The nodes publishing ``topic`` (one entry per publisher: two graphs' /controller appear twice)."""
        return sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in self.get_publishers_info_by_topic(topic))

    def check_deadlines(self) -> None:
        """Realtime: warn when more than 5 % of the last second's periods were stepped late."""
        misses, periods = self.run.counts["deadline_misses"], self.plant.k + self.run.slipped_periods
        d_miss, d_periods = misses - self.misses_at_second[0], periods - self.misses_at_second[1]
        self.misses_at_second = (misses, periods)
        if self.mode == "realtime" and d_periods > 0 and d_miss > 0.05 * d_periods:
            self.on_run_event("warning", f"realtime: {d_miss / d_periods:.0%} of the last second's periods were "
                                         f"stepped late ({d_miss} of {d_periods}): the loop cannot keep up with "
                                         f"{1 / self.scenario.control_period:g} Hz here")

    def realtime_poll(self) -> float:
        """Called by the spin loop between events: step when periods are due; seconds to wait."""
        if self.published_first and self.run.tick():
            self.after_step()
        deadline = self.run.next_deadline()
        if deadline is None:
            return self.scenario.control_period
        return max(0.0, deadline - time.perf_counter())

    # ----- parameters -------------------------------------------------------------------------
    def check_change(self, flat: dict, names: set[str]):
        """``ros2 param set /plant ...``, checked by the rules (``params.check_plant``) as a whole change set
        (:func:`~ftc_ros.run.scenario.plant_change`): a refusal leaves the plant untouched and says why."""
        return plant_change(flat, names, self.scenario.model, self.plant.time)

    def apply_change(self, flat: dict, names: set[str], change) -> None:
        """An accepted change, acting from the next period: the plant's models, then the run's settings."""
        sensor = change.apply(self.plant, self.sensor, self.run)
        t = f"at t={self.plant.time:g} s"
        if any(n.startswith("sensor.") for n in names):
            self.sensor, self.measured = sensor, NOT_MEASURED
            self.get_logger().info(f"encoder model {t}: {'off' if self.sensor is None else 'on'}")
        if any(n.startswith("actuator.") for n in names):
            self.get_logger().info(f"actuator saturation {t}: "
                                   f"{'off' if change.saturation is None else change.saturation.tolist()} Nm")
        if any(n.startswith(("fault.", "fault2.", "uncertainty.")) for n in names):
            rows = [dict(r, joint=self.names[r["joint"]]) for r in change.faults.status(self.plant.time)]
            self.get_logger().info(f"fault/uncertainty updated {t}: {rows}")
            self.last_status_key = None
        for name in names & self.RUN_SETTINGS.keys():
            self.RUN_SETTINGS[name](self, flat[name])
        if "max_real_time_factor" in names and self.gate is not None:
            self.get_logger().info(f"pace {t}: {flat['max_real_time_factor'] or 'as fast as possible'}x real time")

    def _set_pace(self, factor: float) -> None:
        if self.gate is not None:
            self.gate.set_pace(factor, self.plant.k, time.monotonic())

    def _set_clock_period(self, period: float) -> None:
        self.clock_every = max(1, int(round(period / self.scenario.control_period)))

    def _set_republish_period(self, period: float) -> None:
        self.idle_timer.timer_period_ns = seconds_to_ns(period)

    def _set_command_timeout(self, timeout: float) -> None:
        self.run.command_timeout = timeout

    def _set_wait_for(self, count: int) -> None:
        self.wait_for = int(count)

    #: The run's settings a change sets, by name (the rest act through the scenario's change).
    RUN_SETTINGS = {"duration": lambda self, v: self.run.set_duration(v), "command_timeout": _set_command_timeout,
                    "republish_period": _set_republish_period, "wait_for_subscribers": _set_wait_for,
                    "max_real_time_factor": _set_pace, "clock_period": _set_clock_period}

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

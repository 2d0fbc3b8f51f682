"""plant_node: the simulated arm (Pinocchio, Eq. 3), its uncertainty and faults; owns sim time.

Publishes ``/clock``, ``/joint_states`` (effort = torque the actuators deliver after the fault)
and ``/fault_status``; takes ``/joint_commands``. ``mode``:

- ``lockstep``: advances one control period when the command stamped with the current
  state's stamp arrives (deterministic; same numbers as ``ftc-ros simulate``).
- ``realtime``: advances on the wall clock, applying the latest command (zero-order hold);
  counts deadline misses and command latency.

Before the first command, and in realtime when commands stop for ``command_timeout``, the arm
is held by a brake (velocity zero, time still advancing in realtime), reported on /fault_status.
"""

from __future__ import annotations

import math
import sys
import time
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState

from ..faults import FaultError
from ..scenario import Scenario, fault_from_params, uncertainty_from_params
from ..timebase import ns_to_seconds, seconds_to_ns
from .cdr import CdrError, JointStateView, parse_joint_state
from .common import (
    LATEST_QOS,
    STATE_QOS,
    accept,
    declare_all,
    merged_with,
    node_main,
    order_by_name,
    packaged_defaults,
    refuse,
    to_stamp,
)

EXTRA_DEFAULTS = {
    "mode": "lockstep",
    "robot_description_file": "",
    "command_timeout": 0.05,
    "wait_for_subscribers": 0,
    "republish_period": 0.2,
    "fault.onset_mode": "absolute",
}
READ_ONLY = ("mode", "control_period", "integration_step", "initial_positions", "robot_description_file")
DOCS = {
    "mode": "lockstep | realtime (read-only)",
    "duration": "seconds of sim time, then the node exits with code 0; 0 = run until stopped",
    "command_timeout": "realtime: brake when no command arrived for this long (s)",
    "wait_for_subscribers": "do not start before /joint_states has this many subscribers (e.g. a recorder)",
    "republish_period": "lockstep: wall seconds between re-sends of a state that got no command",
    "fault.onset_mode": "absolute (onset = fault.onset) | relative (onset = now + fault.onset, when set)",
}
STATUS_PERIOD_S = 0.1   # /fault_status at least at 10 Hz of sim time
WARN_EVERY_S = 2.0


def plant_defaults() -> dict:
    base = packaged_defaults(prefixes=("fault", "uncertainty"),
                             names=("control_period", "integration_step", "duration", "initial_positions"))
    return {**base, **EXTRA_DEFAULTS}


class PlantNode(Node):
    """The /plant node."""

    def __init__(self):
        super().__init__("plant")
        self.defaults = plant_defaults()
        declare_all(self, self.defaults, READ_ONLY, DOCS)
        flat = merged_with(self, self.defaults, [])
        self.mode = flat["mode"]
        if self.mode not in ("lockstep", "realtime"):
            raise ValueError(f"mode must be 'lockstep' or 'realtime', got {self.mode!r}")
        flat["robot_description_file"] = flat["robot_description_file"] or None
        self.scenario = Scenario.from_params(flat)
        self.plant = self.scenario.make_plant()
        self.names = self.scenario.model.joint_names
        self.duration_ns = seconds_to_ns(flat["duration"])
        self.command_timeout = flat["command_timeout"]
        self.status_every = max(1, int(round(STATUS_PERIOD_S / self.scenario.control_period)))
        self.progress_every = max(1, int(round(1.0 / self.scenario.control_period)))  # a log line per sim second
        self.tau = np.zeros(self.plant.n)   # command in force (zero-order hold)
        self.started = self.braked = False
        self.brake_reason = "waiting for the first command"
        self.done, self.exit_code = False, 0
        self.refused = self.deadline_misses = 0
        self.latencies: deque[float] = deque(maxlen=20000)
        self.sent_wall: dict[int, float] = {}
        self.last_status_key = None
        self.last_warn = self.last_refusal_status = 0.0
        self.status_dirty = False
        self.published_first = False
        self.last_command_wall = 0.0
        self.rt_origin = None
        self.k_at_idle = -1
        self.published = 0   # /joint_states messages sent, re-sends included
        self.wall_start = time.perf_counter()

        self.clock_msg, self.state_msg = ClockMsg(), JointState(name=self.names)
        self.pub_clock = self.create_publisher(ClockMsg, "/clock", STATE_QOS)
        self.pub_state = self.create_publisher(JointState, "/joint_states", STATE_QOS)
        self.pub_status = self.create_publisher(DiagnosticArray, "/fault_status", STATE_QOS)
        self.create_subscription(JointState, "/joint_commands", self.on_command, LATEST_QOS, raw=True)
        self.add_on_set_parameters_callback(self.on_set_parameters)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(flat["republish_period"], self.on_idle, clock=steady)
        self.poll = self.realtime_poll if self.mode == "realtime" else None
        self.wait_for = int(flat["wait_for_subscribers"])
        self.get_logger().info(
            f"{self.mode} plant, joints {self.names}, Ts = {self.scenario.control_period} s, "
            f"duration {ns_to_seconds(self.duration_ns)} s, fault {'on' if self.plant.faults else 'off'}, "
            f"uncertainty {'on' if self.plant.uncertainty is not None else 'off'}")
        self.try_first_publish()

    # ----- publishing -------------------------------------------------------------------------
    def try_first_publish(self) -> None:
        if self.published_first:
            return
        if self.pub_state.get_subscription_count() < self.wait_for:
            return
        self.published_first = True
        self.publish_state()

    def publish_state(self) -> None:
        ns = self.plant.time_ns
        stamp = to_stamp(ns)
        self.published += 1
        msg = self.state_msg
        msg.header.stamp = stamp
        msg.position = self.plant.q.tolist()
        msg.velocity = self.plant.qd.tolist()
        held = self.braked or not self.started
        effort = np.zeros(self.plant.n) if held else self.plant.delivered(self.plant.time, self.tau)
        msg.effort = effort.tolist()
        self.pub_state.publish(msg)          # the state first: it is on the controller's critical path
        self.clock_msg.clock = stamp
        self.pub_clock.publish(self.clock_msg)
        if self.mode == "realtime":
            self.sent_wall[ns] = time.perf_counter()
            if len(self.sent_wall) > 200:
                self.sent_wall.pop(next(iter(self.sent_wall)))
        self.maybe_publish_status()

    def status_key(self):
        t = self.plant.time   # evaluated every step: only the onsets, not the fault signals
        active = tuple(f.active(t) for f in self.plant.faults.faults)
        held = self.braked or not self.started
        return (active, held, held and self.brake_reason, id(self.plant.faults), self.plant.uncertainty is None)

    def maybe_publish_status(self, force: bool = False) -> None:
        key = self.status_key()
        if force or key != self.last_status_key or self.plant.k % self.status_every == 0:
            self.last_status_key = key
            self.pub_status.publish(self.status_message())

    def status_message(self) -> DiagnosticArray:
        t = self.plant.time
        arr = DiagnosticArray()
        arr.header.stamp = to_stamp(self.plant.time_ns)
        fault = DiagnosticStatus(name="plant: actuator fault", hardware_id="tx60l_3dof")
        rows = self.plant.faults.status(t)
        if not rows:
            fault.level, fault.message = DiagnosticStatus.OK, "no fault configured"
        for r in rows:
            joint = self.names[r["joint"]]
            if r["active"]:
                fault.level = DiagnosticStatus.WARN
                fault.message = f"fault active on {joint}: rho={r['rho']:.4g}, bias={r['bias']:.4g} Nm"
            else:
                fault.level = DiagnosticStatus.OK
                fault.message = f"fault armed on {joint}, onset at t={r['onset']:g} s"
            fault.values += [KeyValue(key=k, value=v) for k, v in (
                ("joint", joint), ("active", str(r["active"]).lower()), ("onset", f"{r['onset']:.9g}"),
                ("rho", f"{r['rho']:.9g}"), ("bias", f"{r['bias']:.9g}"))]
        fault.values.append(KeyValue(key="uncertainty", value="on" if self.plant.uncertainty is not None else "off"))
        run = DiagnosticStatus(name="plant: run", hardware_id="tx60l_3dof")
        held = self.braked or not self.started
        run.level = DiagnosticStatus.WARN if held else DiagnosticStatus.OK
        run.message = f"brake: holding the arm ({self.brake_reason})" if held else f"{self.mode}: running"
        values = [("mode", self.mode), ("brake", str(held).lower()), ("time", f"{t:.9g}"),
                  ("steps", str(self.plant.k)), ("refused_commands", str(self.refused))]
        if self.mode == "realtime":
            values += [("deadline_misses", str(self.deadline_misses))]
            if self.latencies:
                lat = np.array(self.latencies) * 1e3
                values += [("latency_p50_ms", f"{np.percentile(lat, 50):.3f}"),
                           ("latency_p99_ms", f"{np.percentile(lat, 99):.3f}")]
        run.values = [KeyValue(key=k, value=v) for k, v in values]
        arr.status = [fault, run]
        return arr

    # ----- commands ---------------------------------------------------------------------------
    def warn_throttled(self, text: str) -> None:
        """A refused command: warn (every 2 s at most) and update /fault_status (10 Hz at most)."""
        now = time.monotonic()
        if now - self.last_warn >= WARN_EVERY_S:
            self.last_warn = now
            self.get_logger().warning(f"{text} (refused so far: {self.refused})")
        self.status_dirty = True
        if now - self.last_refusal_status >= STATUS_PERIOD_S:
            self.publish_status_now()

    def publish_status_now(self) -> None:
        self.last_refusal_status, self.status_dirty = time.monotonic(), False
        self.pub_status.publish(self.status_message())

    def validate(self, msg: JointStateView) -> np.ndarray | None:
        """The commanded torque in URDF joint order, or None (refused, with a warning)."""
        tau = order_by_name(msg.name, msg.effort, self.names)
        if tau is None:
            self.refused += 1
            self.warn_throttled(f"refused /joint_commands: names {msg.name} with {len(msg.effort)} efforts; "
                                f"expected one effort for each of {self.names}")
            return None
        if not np.all(np.isfinite(tau)):
            self.refused += 1
            self.warn_throttled(f"refused /joint_commands: non-finite effort {tau.tolist()}")
            return None
        return tau

    def on_command(self, data: bytes) -> None:
        if self.done:
            return
        try:
            msg = parse_joint_state(data)
        except CdrError as exc:
            self.refused += 1
            self.warn_throttled(f"refused /joint_commands: {exc}")
            return
        tau = self.validate(msg)
        if tau is None:
            return
        stamp = msg.stamp_ns
        if self.mode == "lockstep":
            if stamp == self.plant.time_ns and self.published_first:
                self.apply_and_step(tau)
            return
        sent = self.sent_wall.get(stamp)
        if sent is not None:
            self.latencies.append(time.perf_counter() - sent)
        self.tau, self.last_command_wall = tau, time.perf_counter()
        if not self.started:
            self.started = True
            self.rt_origin = (time.perf_counter(), self.plant.k)
            self.wall_start = self.rt_origin[0]

    def apply_and_step(self, tau: np.ndarray) -> None:
        if not self.started:
            self.wall_start = time.perf_counter()
        self.tau, self.started, self.braked = tau, True, False
        self.safe_advance(tau)
        self.after_step()

    def safe_advance(self, tau: np.ndarray) -> None:
        """One control period; if the integration leaves the finite numbers, brake where the arm was."""
        q, qd = self.plant.q, self.plant.qd
        self.plant.advance(tau)
        if np.all(np.isfinite(self.plant.q)) and np.all(np.isfinite(self.plant.qd)):
            return
        self.plant.q, self.plant.qd = q, np.zeros_like(qd)
        self.braked, self.brake_reason = True, f"integration diverged under command {tau.tolist()}"
        self.get_logger().error(f"t={self.plant.time:g} s: {self.brake_reason}; holding the arm",
                                throttle_duration_sec=2.0)

    def after_step(self) -> None:
        self.publish_state()
        if self.plant.k % self.progress_every == 0:
            self.get_logger().info(f"progress t={self.plant.time:g} s")
        if self.duration_ns > 0 and self.plant.time_ns >= self.duration_ns:
            wall = time.perf_counter() - self.wall_start
            timing = ""
            if self.mode == "realtime" and self.latencies:
                lat = np.array(self.latencies) * 1e3
                timing = (f"; deadline misses {self.deadline_misses} ({self.deadline_misses / self.plant.k:.2%}); "
                          f"command latency p50 {np.percentile(lat, 50):.3f} ms p99 {np.percentile(lat, 99):.3f} ms "
                          f"max {lat.max():.3f} ms over {lat.size} commands")
            self.get_logger().info(f"duration reached at t={self.plant.time:g} s after {self.plant.k} steps in "
                                   f"{wall:.3f} s wall ({self.plant.k / wall:.1f} steps/s); "
                                   f"{self.published} states published; refused commands: {self.refused}{timing}")
            self.maybe_publish_status(force=True)
            self.done = True

    # ----- timers -----------------------------------------------------------------------------
    def on_idle(self) -> None:
        """Wall-clock tick: start when subscribers are there, re-send an unanswered state."""
        if self.done:
            return
        if self.status_dirty:   # a refusal whose report the 10 Hz limit held back
            self.publish_status_now()
        if not self.published_first:
            self.try_first_publish()
        elif not self.started:
            self.publish_state()   # nobody has answered the first state yet: it may have been missed
        elif self.mode == "lockstep" and self.plant.k == self.k_at_idle:
            # stalled for a whole period: time stands still (the arm is held); say so, and re-send the
            # state for a late or restarted controller
            if self.started and not self.braked:
                self.braked = True
                self.brake_reason = f"no command for the state at t={self.plant.time:g} s (controller gone?)"
                self.get_logger().warning(f"lockstep: {self.brake_reason}; holding and re-sending the state")
            self.publish_state()
        self.k_at_idle = self.plant.k

    def realtime_poll(self) -> float:
        """Called by the spin loop between events: step when periods are due; seconds to wait."""
        self.on_realtime_tick()
        if self.rt_origin is None:
            return self.scenario.control_period
        origin_wall, origin_k = self.rt_origin
        next_due = origin_wall + (self.plant.k - origin_k + 1) * self.scenario.control_period
        return max(0.0, next_due - time.perf_counter())

    def on_realtime_tick(self) -> None:
        if self.done or not self.published_first:
            return
        if not self.started:
            self.publish_state()
            return
        origin_wall, origin_k = self.rt_origin
        due = origin_k + int((time.perf_counter() - origin_wall) / self.scenario.control_period)
        steps = due - self.plant.k
        if steps <= 0:
            return
        self.deadline_misses += steps - 1
        for _ in range(steps):
            if time.perf_counter() - self.last_command_wall > self.command_timeout:
                if not self.braked:
                    self.get_logger().warning(f"no command for {self.command_timeout * 1e3:.0f} ms: brake on")
                self.braked, self.brake_reason = True, f"no command for over {self.command_timeout * 1e3:.0f} ms"
                self.plant.hold()
            else:
                if self.braked:
                    self.get_logger().info("commands are back: brake released")
                self.braked = False
                self.safe_advance(self.tau)
            if self.duration_ns > 0 and self.plant.time_ns >= self.duration_ns:
                break
        self.after_step()

    # ----- parameters -------------------------------------------------------------------------
    def on_set_parameters(self, params):
        names = {p.name for p in params}
        flat = merged_with(self, self.defaults, params)
        for key in ("duration", "command_timeout"):
            if key in names and not (math.isfinite(flat[key]) and flat[key] >= 0):
                return refuse(f"{key} must be a finite number >= 0, got {flat[key]}")
        try:
            faults = fault_from_params(flat, self.names, now=self.plant.time)
            uncertainty = uncertainty_from_params(flat, self.plant.n)
        except (FaultError, ValueError, TypeError) as exc:
            return refuse(str(exc))
        if any(n.startswith(("fault.", "uncertainty.")) for n in names):
            self.plant.faults = faults
            self.plant.set_uncertainty(uncertainty)
            self.get_logger().info(f"fault/uncertainty updated at t={self.plant.time:g} s: "
                                   f"{[dict(r, joint=self.names[r['joint']]) for r in faults.status(self.plant.time)]}")
            self.last_status_key = None
        if "duration" in names:
            self.duration_ns = seconds_to_ns(flat["duration"])
        if "command_timeout" in names:
            self.command_timeout = flat["command_timeout"]
        return accept()

    def close(self) -> None:
        """Give reliable publishers a moment to deliver the last samples."""
        time.sleep(0.2)


def main(argv: list[str] | None = None) -> int:
    return node_main("plant_node", __doc__, plant_defaults, PlantNode, argv)


if __name__ == "__main__":
    sys.exit(main())

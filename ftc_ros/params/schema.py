"""Every node's parameters, declared once, without ROS: one table per node.

Each row is a :class:`~ftc_ros.rules.Param`: the default (or :data:`FROM_FILE`, the packaged
config/paper.yaml's value: the paper's scenario), the rule (meaning, unit, what is allowed) and
whether it is read-only; whatever is not read-only may change while running, under the same rule.
From these tables come: the nodes' declarations (type from the default, description, read-only),
``<node> --help`` and ``ftc-ros param describe``, the checks at start-up and on ``ros2 param set``
(:func:`check_plant`, :func:`check_controller`, :func:`check_trajectory`, and the rules of the
recorder, the live view and the link), the names ``--set``, ``--event`` and study files may use,
and their types. Parameters owned by a model are declared next to it and folded in here: the
encoders' ``sensor.*`` (:mod:`ftc_ros.arm.sensors`), the link's ``link.*``
(:mod:`ftc_ros.params.link`), ``detection.*`` (:mod:`ftc_ros.laws.detection`) and each law's gains
(its dataclass, :mod:`ftc_ros.laws.base`; a law found through the ``ftc_ros.laws`` entry points
that the file does not mention gets its gains' own defaults). Every refusal is one
:class:`~ftc_ros.rules.ParamError`.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..arm.engines import ENGINES, mujoco_available
from ..arm.faults import FAULT_KINDS, SIGNAL_FORMS, TIME_ORIGINS
from ..arm.resources import EXAMPLE_ROBOTS
from ..arm.sensors import PARAMS as SENSOR_PARAMS
from ..arm.sensors import sensor_from_params
from ..laws import LAWS, GainError, gains_for, law_class
from ..laws.base import gain_allowed, gain_ok
from ..laws.detection import PARAMS as DETECTION_PARAMS
from ..rules import (
    FROM_FILE,
    Cross,
    EventError,
    Param,
    ParamError,
    Rule,
    at_least,
    boolean,
    check,
    choice,
    cpu_list,
    finite_vector,
    integer_at_least,
    integer_in,
    number,
    number_in,
    positive,
    rules_of,
    seconds_in,
    strings,
    text,
    unknown_param,
)
from ..wire.messages import INTERFACES, CommandInterface
from ..wire.topics import RUN_TOPICS
from .events import parse_event
from .files import packaged_params, params_file_sections
from .link import PARAMS as LINK_PARAMS
from .objects import fault_from_params, trajectory_from_params, uncertainty_from_params


def existing_file_or_empty(doc: str = "") -> Rule:
    """A URDF path that exists, a robot name of example-robot-data, or empty (the packaged arm)."""
    return Rule(f"the path of an existing URDF, a robot name ({', '.join(EXAMPLE_ROBOTS)}: example-robot-data), "
                "or empty: the packaged arm",
                lambda x: isinstance(x, str) and (x == "" or x in EXAMPLE_ROBOTS or Path(x).is_file()), doc)


def event_list(doc: str = "") -> Rule:
    """A list of ``T:NODE:NAME=VALUE`` strings, each well formed (:func:`~ftc_ros.params.events.parse_event`;
    whether NAME may change and VALUE is allowed: :func:`check_events`); an empty string is none."""
    def ok(x: Any) -> bool:
        if not isinstance(x, (list, tuple)) or not all(isinstance(e, str) for e in x):
            return False
        try:
            [parse_event(e) for e in x if e]
        except EventError:
            return False
        return True
    return Rule("a list of T:NODE:NAME=VALUE strings (e.g. 12.0:/controller:control_law=aftc_stsmc)", ok, doc)


def joint_ref(doc: str = "", empty: bool = False) -> Rule:
    """A joint by URDF name or 1-based number (which joints the robot has: the faults' cross rule)."""
    words = "a joint name of the URDF (joint2) or its 1-based number" + (" (empty: none)" if empty else "")
    return Rule(words, lambda x: (isinstance(x, str) and (empty or x != ""))
                or (isinstance(x, int) and not isinstance(x, bool) and x >= 1), doc, types="str | int")


def topic_list(doc: str = "") -> Rule:
    """A list of the run's topics (:data:`ftc_ros.wire.topics.RUN_TOPICS`)."""
    return Rule(f"a list of the run's topics ({', '.join(RUN_TOPICS)})",
                lambda x: isinstance(x, (list, tuple)) and all(t in RUN_TOPICS for t in x), doc)


#: The safety brake's defaults (:class:`ftc_ros.run.plant_run.SafeRange`): how far past a URDF limit an arm may
#: be, and how many times its velocity limit, before the brake holds it.
POSITION_MARGIN = math.pi   # rad beyond a joint limit
VELOCITY_FACTOR = 10.0      # times a URDF velocity limit


# ----- shared rows ---------------------------------------------------------------------------------
PRIORITY = integer_in(0, 99, "SCHED_FIFO priority of the process in realtime runs (as ros2_control's); a lockstep run "
                             "takes normal priority; 0 = normal scheduling")
URDF = Param("", existing_file_or_empty("URDF of the arm"), read_only=True)
#: ``cpu_affinity``, as ros2_control's controller manager takes it: the CPUs every thread of the process
#: may run on, set at start; a CPU the process may not use is said once and the node runs unpinned.
AFFINITY = Param([-1], cpu_list("CPUs every thread of the process may run on (as ros2_control's "
                                "cpu_affinity), set at start; [-1]: the operating system's choice (ftc-ros "
                                "experiment --pin: the lockstep ping-pong on one CPU, the recorder on another)"),
                 read_only=True)
EVENTS = Param([""], event_list("changes scheduled at sim times (--event): the node applies its own at the first "
                               "control period whose time is >= T"), read_only=True)

#: How commands travel, on /controller and /plant alike (:class:`~ftc_ros.wire.messages.CommandInterface`).
COMMAND_INTERFACE: dict[str, Param] = {
    "command_interface": Param("joint_state", choice(INTERFACES, "joint_state: sensor_msgs/JointState on "
                                                     "/joint_commands, effort by name, stamped with the state it "
                                                     "answers (lockstep needs it); ros2_control: "
                                                     "std_msgs/Float64MultiArray in the order of joints, no stamp, as "
                                                     "effort_controllers/JointGroupEffortController takes it "
                                                     "(realtime)"), read_only=True),
    "command_topic": Param("", text("topic of the commands; empty: /joint_commands (joint_state) or "
                                    "/effort_controller/commands (ros2_control)"), read_only=True),
    "joints": Param([""], strings("order of the values of a ros2_control command (the effort controller's joints "
                                  "parameter): the robot's controlled joints, each once; empty: the model's order"),
                    read_only=True),
}

#: A fault signal's parts (``fault.rho.*``, ``fault.bias.*``, and fault2's): (rule, meaning, unit).
_SIGNAL = {
    "form": (lambda doc, unit: choice(SIGNAL_FORMS, doc), "value(t) = offset + amplitude sin(omega (t - t0) + "
             "phase); offset; or offset + amplitude min(1, max(0, (t - t0) / ramp_time))", ""),
    "offset": (number, "offset of the signal", ""),
    "amplitude": (number, "amplitude of the signal", ""),
    "omega": (number, "angular frequency of the signal", "rad/s"),
    "phase": (number, "phase of the signal", "rad"),
    "time_origin": (lambda doc, unit: choice(TIME_ORIGINS, doc), "t0 of the signal: 0 (absolute) or the fault's "
                    "onset", ""),
    "ramp_time": (positive, "form ramp: the time the signal takes from offset to offset + amplitude", "s"),
}
#: A second fault slot's defaults (``fault2.*``, not in the paper's file): off, Eq. 2 with nothing in it.
_FAULT2_DEFAULTS = {"enabled": False, "joint": "", "onset": 0.0, "form": "constant", "offset": 0.0, "amplitude": 0.0,
                    "omega": 0.0, "phase": 0.0, "time_origin": "absolute", "ramp_time": 1.0}
#: The actuator fault (Eq. 2, 55) and the uncertainty (Eq. 46): checked by building them.
FAULT: dict[str, Param] = {
    "fault.enabled": Param(FROM_FILE, boolean("the actuator fault of Eq. 2 on or off")),
    "fault.joint": Param(FROM_FILE, joint_ref("the faulty joint")),
    "fault.onset": Param(FROM_FILE, number("time t_f from which the fault acts (Eq. 55)", "s")),
    "fault.kind": Param("actuator", choice(FAULT_KINDS, "actuator: the loss of effectiveness and bias of Eq. 2 "
                                                        "(fault.rho, fault.bias); free (not in the paper): the joint "
                                                        "gets no torque at all from the onset and swings under "
                                                        "gravity (rho = 1, f = 0; fault.rho and fault.bias do not "
                                                        "apply); locked (not in the paper): a brake "
                                                        "holds the joint at its position from the first control "
                                                        "period at or after the onset, the others move on")),
    "fault.intermittent.period": Param(0.0, at_least(0.0, "intermittent fault (not in the paper): it acts in the "
                                                          "windows onset + k period <= t < onset + (k + duty) "
                                                          "period; 0: permanent (Eq. 55)", "s", hi=1e6)),
    "fault.intermittent.duty": Param(0.5, number_in(0.0, 1.0, "intermittent fault: the share of each period it acts "
                                                              "(> 0)")),
    **{f"fault.{part}.{key}": Param(FROM_FILE if key != "ramp_time" else 1.0, rule(f"{what}: {doc}", unit))
       for part, what in (("rho", "loss of effectiveness rho(t) of Eq. 2, < 1"), ("bias", "bias f(t) of Eq. 2 [Nm]"))
       for key, (rule, doc, unit) in _SIGNAL.items()},
    "fault2.enabled": Param(False, boolean("a second actuator fault (or lock) on another joint, at the same time as "
                                           "fault.* (not in the paper)")),
    "fault2.joint": Param("", joint_ref("the second faulty joint", empty=True)),
    "fault2.onset": Param(0.0, number("time from which the second fault acts", "s")),
    "fault2.kind": Param("actuator", choice(FAULT_KINDS, "as fault.kind, for the second fault")),
    "fault2.intermittent.period": Param(0.0, at_least(0.0, "as fault.intermittent.period, for the second fault",
                                                       "s", hi=1e6)),
    "fault2.intermittent.duty": Param(0.5, number_in(0.0, 1.0, "as fault.intermittent.duty, for the second fault")),
    "fault2.onset_mode": Param("absolute", choice(("absolute", "relative"), "as fault.onset_mode, for the second "
                                                                          "fault")),
    **{f"fault2.{part}.{key}": Param(_FAULT2_DEFAULTS[key], rule(f"{what}: {doc}", unit))
       for part, what in (("rho", "second fault's rho(t), < 1"), ("bias", "second fault's bias f(t) [Nm]"))
       for key, (rule, doc, unit) in _SIGNAL.items()},
    "uncertainty.enabled": Param(FROM_FILE, boolean("the uncertainty Xi of Eq. 46 on or off")),
    "uncertainty.coulomb": Param(FROM_FILE, finite_vector("Coulomb friction of Eq. 46: Xi_i += coulomb_i sgn(q_i)",
                                                          "Nm")),
    "uncertainty.viscous": Param(FROM_FILE, finite_vector("viscous friction of Eq. 46: Xi_i += viscous_i q_dot_i",
                                                          "Nm s/rad")),
}

# ----- /plant ---------------------------------------------------------------------------------------
PLANT: dict[str, Param] = {
    "control_period": Param(FROM_FILE, at_least(0.0, "control period: the command is held over it", "s", strict=True),
                            read_only=True),
    "integration_step": Param(FROM_FILE, at_least(0.0, "RK4 step", "s", strict=True), read_only=True),
    "duration": Param(FROM_FILE, at_least(0.0, "sim time after which the node exits with code 0; 0 = run until "
                                               "stopped", "s")),
    "initial_positions": Param(FROM_FILE, finite_vector("q(0)", "rad"), read_only=True),
    **FAULT,
    "mode": Param("lockstep", choice(("lockstep", "realtime"), "lockstep: one period per answered state; realtime: "
                                                               "wall clock"), read_only=True),
    "engine": Param("pinocchio", choice(ENGINES, "the forward dynamics the plant integrates (the same RK4, faults, "
                                                 "uncertainty, saturation and encoders around each): pinocchio "
                                                 "(Pinocchio's ABA, compiled; the reference), serial (the package's "
                                                 "own ABA for revolute arms, compiled: about 2x cheaper, equal to "
                                                 "Pinocchio's within round-off) or mujoco (mj_forward; the mujoco "
                                                 "extra)"),
                    read_only=True),
    "payload_scale": Param(1.0, at_least(0.0, "the last link's mass and rotational inertia in the plant, times "
                                              "the URDF's (not in the paper: a payload the controller's model does "
                                              "not know; engine pinocchio)", strict=True, hi=1e3), read_only=True),
    "mjcf_file": Param("", text("engine mujoco: an MJCF of the arm whose joints carry the URDF's names; empty: "
                                "MuJoCo compiles the URDF (visual and collision geometry removed)"), read_only=True),
    "robot_description_file": URDF,
    "command_timeout": Param(0.05, at_least(0.0, "realtime: brake when no command arrived for this long", "s",
                                            strict=True, hi=3600.0)),
    "wait_for_subscribers": Param(0, integer_at_least(0, "start only when /joint_states has this many subscribers")),
    "republish_period": Param(0.2, at_least(0.01, "lockstep: wall time after which an unanswered state is re-sent "
                                                  "and the stall reported", "s", hi=3600.0)),
    "clock_period": Param(0.01, at_least(0.0, "sim time between /clock messages; 0 = every control period", "s",
                                         hi=3600.0)),
    "thread_priority": Param(50, PRIORITY, read_only=True),
    "cpu_affinity": AFFINITY,
    "machine_check": Param(True, boolean("realtime: before the run, measure what this machine allows at the "
                                         "control period (a busy thread's lost periods, two DDS hops: 0.7 s) and say "
                                         "in one line whether it is feasible; the summary compares the loop with it"),
                           read_only=True),
    "realtime_policy": Param("slip", choice(("slip", "catch_up"),
                                            "realtime, after a stall of the plant itself: slip = step one period and "
                                            "let sim time fall behind the wall clock; catch_up = integrate every "
                                            "missed period under the held command"), read_only=True),
    "summary_file": Param("", text("write the run summary (JSON) here, every wall second and at the end; empty: "
                                   "none"), read_only=True),
    "safety.position_margin": Param(POSITION_MARGIN, at_least(
        0.0, "brake when a joint passes its URDF limit by more than this", "rad", strict=True)),
    "safety.velocity_factor": Param(VELOCITY_FACTOR, at_least(
        1.0, "brake when a joint's speed exceeds this times its URDF limit")),
    "wait_for_recorder": Param(True, boolean("lockstep: do not run more than recorder_lead periods ahead of a "
                                             "recorder on the graph (/recorder/progress): every message of the run "
                                             "is in the bag"), read_only=True),
    "recorder_lead": Param(200, integer_in(1, 1000, "lockstep: periods the plant may run ahead of the recorder"),
                           read_only=True),
    "max_real_time_factor": Param(0.0, at_least(0.0, "lockstep: sim time advances at most this many times wall "
                                                     "time (like Gazebo's real-time factor); 0 = as fast as possible",
                                                hi=1e6)),
    "fault.onset_mode": Param("absolute", choice(("absolute", "relative"),
                                                 "absolute: onset = fault.onset; relative: onset = now + fault.onset, "
                                                 "when set")),
    "actuator.saturate": Param(False, boolean("saturate the delivered torque at actuator.effort_limits")),
    "actuator.effort_limits": Param([0.0], Rule(
        "a list of numbers in [0, 1e9] (one per joint, or one for all; 0: the URDF's limit)",
        lambda x: isinstance(x, (list, tuple)) and len(x) > 0 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and 0 <= v <= 1e9
            for v in x), "effort limit per joint", "Nm")),
    **SENSOR_PARAMS,
    **COMMAND_INTERFACE,
    "events": EVENTS,
}

# ----- /controller (the laws' gains are added from their dataclasses: controller_table) -----------
CONTROLLER: dict[str, Param] = {
    "control_period": Param(FROM_FILE, at_least(0.0, "control period the law is designed for", "s", strict=True),
                            read_only=True),
    "robot_description_file": URDF,
    "switch_blend_time": Param(0.1, at_least(0.0, "on a law switch, the torque is blended from the old to the new "
                                                  "law over this time", "s", hi=3600.0)),
    "publish_signals": Param(True, boolean("publish the law's internal signals on /controller/...")),
    "signal_decimation": Param(10, integer_at_least(1, "publish the signals every N-th step (10: 100 Hz at 1 ms)")),
    "max_effort": Param(1.0e6, at_least(0.0, "refuse the law's own output beyond this |torque| (and any non-finite "
                                             "one): publish nothing, say so", "Nm", strict=True)),
    "thread_priority": Param(50, PRIORITY, read_only=True),
    "cpu_affinity": AFFINITY,
    "autostart": Param(True, boolean("configure and activate at start (the lifecycle node's transitions, "
                                     "at once); false: start unconfigured, commanding nothing until "
                                     "configured and activated (ftc-ros lifecycle set /controller ...)"),
                       read_only=True),
    **DETECTION_PARAMS,
    **COMMAND_INTERFACE,
    "events": EVENTS,
}

# ----- /trajectory ----------------------------------------------------------------------------------
TRAJECTORY: dict[str, Param] = {
    "control_period": Param(FROM_FILE, at_least(0.0, "spacing of the reference samples", "s", strict=True),
                            read_only=True),
    "trajectory.amplitude": Param(FROM_FILE, finite_vector("A of Eq. 45 per joint", "rad"), read_only=True),
    "trajectory.omega": Param(FROM_FILE, number("omega of Eq. 45", "rad/s"), read_only=True),
    "trajectory.offset": Param(FROM_FILE, finite_vector("c of Eq. 45 per joint", "rad"), read_only=True),
    "horizon": Param(0.2, at_least(0.0, "seconds of reference in each /reference message", "s", strict=True),
                     read_only=True),
    "robot_description_file": URDF,
    "cpu_affinity": AFFINITY,
    "events": EVENTS,
}

# ----- /link, /recorder, /foxglove ------------------------------------------------------------------
LINK: dict[str, Param] = {"control_period": Param(FROM_FILE, at_least(0.0, "control period", "s", strict=True),
                                                  read_only=True), **LINK_PARAMS}

RECORDER: dict[str, Param] = {
    "output": Param("", text("bag directory (default bag_<date>_<time>)"), read_only=True),
    "cpu_affinity": AFFINITY,
    "topics": Param(list(RUN_TOPICS), topic_list("topics to record"), read_only=True),
    "metadata_file": Param("", text("YAML of extra run metadata to store (empty: none)"), read_only=True),
    "parameter_nodes": Param(["/plant", "/controller", "/trajectory"],
                             strings("nodes whose parameters are stored in the bag"), read_only=True),
    "ready_file": Param("", text("written (a line per topic, then `node NAME` per node on the graph) once this "
                                 "recorder has seen a publisher of every ready_topics topic for 1 s: a launcher "
                                 "starts the plant after it, so that no sample is lost to discovery (empty: none)"),
                        read_only=True),
    "ready_topics": Param([""], strings("topics whose publishers must be seen before ready_file is written"),
                          read_only=True),
    "chunk_size": Param(128 * 1024, integer_at_least(1024, "bytes of messages per MCAP chunk"), read_only=True),
    "batch_period": Param(0.05, seconds_in(0.0, 10.0, "wall s between drains of the queues"), read_only=True),
    "flush_period": Param(0.5, seconds_in(0.0, 10.0, "wall s between writes of the chunk in progress to disk (what "
                                                     "a kill may lose)"), read_only=True),
    "stop_when_done": Param(True, boolean("finish the bag and exit once the plant says its run is done (state done "
                                          "on /fault_status) and the states up to its last step are written, or "
                                          "after done_grace; false: record until stopped (Ctrl-C)"), read_only=True),
    "done_grace": Param(2.0, seconds_in(0.0, 3600.0, "stop_when_done: wall s without a new state, after the "
                                                    "plant's end, before a bag that is not complete is finished "
                                                    "as it is"), read_only=True),
    "queue_depth": Param(1000, integer_at_least(1, "messages each topic's reliable queue holds between drains (1 s "
                                                   "at 1 kHz; lockstep needs recorder_lead; a deeper queue lets the "
                                                   "graph's DDS histories grow: docs/performance-notes.md, Memory)"),
                         read_only=True),
}

FOXGLOVE: dict[str, Param] = {
    "port": Param(8765, integer_in(0, 65535, "WebSocket port (foxglove_bridge's default 8765; 0: any free port, "
                                             "logged)"), read_only=True),
    "host": Param("127.0.0.1", text("address to listen on (127.0.0.1: this machine only; 0.0.0.0: the network)"),
                  read_only=True),
    "topics": Param(list(RUN_TOPICS), topic_list("topics to serve (besides the derived /tf and /tf_static)"),
                    read_only=True),
    "parameter_nodes": Param(["/plant", "/controller"],
                             strings("nodes whose parameters Foxglove's Parameters panel lists and sets"),
                             read_only=True),
    "drain_period": Param(0.02, seconds_in(0.0, 10.0, "wall s between drains of the subscriptions"), read_only=True),
    "queue_depth": Param(2000, integer_at_least(1, "messages each subscription holds between drains"),
                         read_only=True),
    "backlog": Param(1024, integer_at_least(1, "messages buffered per client; a slow client loses its oldest, the "
                                               "graph never waits"), read_only=True),
    "writable": Param([""], strings("/<node>.<name> patterns (fnmatch: * and ?) a live-view client may set, e.g. "
                                    "/controller.control_law; [\"\"]: none, the view is read-only; a value set still "
                                    "passes the node's own rules"), read_only=True),
    "allowed_origins": Param(["none", "https://app.foxglove.dev"],
                             strings("Origin headers of WebSocket upgrades that may connect (a web page elsewhere "
                                     "is refused, HTTP 403); none: a client that sends no Origin (every "
                                     "non-browser client)"), read_only=True),
}

#: Parameters every rclpy node has; a ``--set`` of them is passed on, not refused.
ROS_BUILTIN = ("use_sim_time",)

PLANT_RULES, TRAJECTORY_RULES, CONTROLLER_RULES = rules_of(PLANT), rules_of(TRAJECTORY), rules_of(CONTROLLER)
RECORDER_RULES, FOXGLOVE_RULES = rules_of(RECORDER), rules_of(FOXGLOVE)
RECORDER_DEFAULTS = {name: p.default for name, p in RECORDER.items()}
FOXGLOVE_DEFAULTS = {name: p.default for name, p in FOXGLOVE.items()}


def law_defaults(name: str) -> dict[str, Any]:
    """``{law.gain: default}`` of a registered law, from its gains dataclass (vectors as lists)."""
    out = {}
    for f in dataclasses.fields(law_class(name).Gains):
        value = f.default
        out[f"{name}.{f.name}"] = [float(v) for v in value] if isinstance(value, tuple) else value
    return out




def controller_table() -> dict[str, Param]:
    """/controller's table: ``control_law``, every registered law's gains (the packaged values, in
    the file's order, then the law's own defaults), then :data:`CONTROLLER`."""
    packaged = packaged_params()
    law = Param(FROM_FILE, Rule("one of " + ", ".join(LAWS), lambda x: x in LAWS,
                                "the active control law (changeable at run time)"))
    gains: dict[str, Param] = {}
    for name in LAWS:
        own = law_defaults(name)
        keys = [k for k in packaged if k in own] + [k for k in own if k not in packaged]
        for key in keys:
            gains[key] = Param(packaged[key] if key in packaged else own[key], gain_rule(key))
    return {"control_law": law, "control_period": CONTROLLER["control_period"], **gains,
            **{k: v for k, v in CONTROLLER.items() if k != "control_period"}}


def resolve_defaults(table: dict[str, Param]) -> dict[str, Any]:
    """``{name: default}`` of a table, :data:`FROM_FILE` read from the packaged config/paper.yaml."""
    packaged = None
    out = {}
    for name, p in table.items():
        if p.default == FROM_FILE:
            packaged = packaged_params() if packaged is None else packaged
            out[name] = packaged[name]
        else:
            out[name] = p.default
    return out


@dataclass(frozen=True)
class NodeParams:
    """One node's declared parameters (``table()``): its defaults, read-only names, rules and help."""

    node: str
    table: Callable[[], dict[str, Param]]

    def defaults(self) -> dict[str, Any]:
        """Every parameter's default, in declaration order."""
        return resolve_defaults(self.table())

    @property
    def read_only(self) -> tuple[str, ...]:
        """The parameters fixed once the node runs."""
        return tuple(name for name, p in self.table().items() if p.read_only)

    @property
    def rules(self) -> dict[str, Rule]:
        """Every parameter's rule."""
        return rules_of(self.table())

    def describe(self, name: str, defaults: dict[str, Any] | None = None) -> dict[str, Any]:
        """Like ``ros2 param describe``: type, default, read-only, meaning, unit and what is allowed
        (``defaults``: this node's, when the caller has them already)."""
        table = self.table()
        defaults = resolve_defaults(table) if defaults is None else defaults
        if name not in table:
            raise unknown_param(name, unknown_message(name, table, f"/{self.node}"))
        p, value = table[name], defaults[name]
        also = [c.requires for c in CROSS.get(self.node, ()) if name in c.names]
        return {"node": f"/{self.node}", "name": name, "type": _type_name(value), "default": value,
                "read_only": p.read_only, "doc": p.rule.doc, "unit": p.rule.unit, "allowed": p.rule.allowed,
                "also": also}

    def docs(self) -> dict[str, str]:
        """One help line per parameter: meaning [unit]; allowed; read-only."""
        out, defaults = {}, self.defaults()   # one read of the parameter file, not one per parameter
        for name in defaults:
            d = self.describe(name, defaults)
            unit = f" [{d['unit']}]" if d["unit"] else ""
            ro = "; read-only" if d["read_only"] else ""
            also = "".join(f"; also {a}" for a in d["also"])
            out[name] = f"{d['doc']}{unit}; {d['allowed']}{also}{ro}".strip("; ")
        return out


NODES: dict[str, NodeParams] = {
    "plant": NodeParams("plant", lambda: PLANT),
    "controller": NodeParams("controller", controller_table),
    "trajectory": NodeParams("trajectory", lambda: TRAJECTORY),
    "link": NodeParams("link", lambda: LINK),
    "recorder": NodeParams("recorder", lambda: RECORDER),
    "foxglove": NodeParams("foxglove", lambda: FOXGLOVE),
}


def node_params(node: str) -> NodeParams:
    """The parameters of ``/plant``, ``/controller``, ``/trajectory``, ``/link``, ``/recorder`` or
    ``/foxglove`` (with or without the slash)."""
    name = node.strip("/")
    if name not in NODES:
        raise ParamError("node", node, "a node of ftc_ros", f"no parameters known for node {node!r}; nodes: "
                         + ", ".join(f"/{n}" for n in NODES))
    return NODES[name]


def plant_defaults() -> dict[str, Any]:
    """/plant's defaults."""
    return NODES["plant"].defaults()


def controller_defaults() -> dict[str, Any]:
    """/controller's defaults (every registered law's gains among them)."""
    return NODES["controller"].defaults()


def trajectory_defaults() -> dict[str, Any]:
    """/trajectory's defaults."""
    return NODES["trajectory"].defaults()


def link_defaults() -> dict[str, Any]:
    """/link's defaults."""
    return NODES["link"].defaults()


PLANT_READ_ONLY = NODES["plant"].read_only
CONTROLLER_READ_ONLY = tuple(name for name, p in CONTROLLER.items() if p.read_only)


# ----- the rules over several parameters ------------------------------------------------------------
def _step_within_period(flat, _joints) -> None:
    if flat["integration_step"] > flat["control_period"]:
        raise ParamError("integration_step", flat["integration_step"], "<= control_period")


def _engine_installed(flat, _joints) -> None:
    if flat["engine"] == "mujoco" and not mujoco_available():
        raise ParamError("engine", "mujoco", "pinocchio here: the mujoco package is not installed (pip install "
                         "mujoco; ./scripts/setup-venv installs it)")


def _mjcf_exists(flat, _joints) -> None:
    if flat["mjcf_file"] and not Path(flat["mjcf_file"]).is_file():
        raise ParamError("mjcf_file", flat["mjcf_file"], "the path of an existing MJCF file, or empty")


def _interface_fits_mode(flat, _joints) -> None:
    if flat["command_interface"] == "ros2_control" and flat.get("mode", "realtime") == "lockstep":
        raise ParamError("command_interface", "ros2_control", "joint_state when mode is lockstep (a ros2_control "
                         "command carries no stamp to pair with its state: use mode realtime)")


def _one_per_joint(name: str) -> Cross:
    def test(flat, joints) -> None:
        if len(flat[name]) != len(joints):
            raise ParamError(name, flat[name], f"{len(joints)} values, one per joint")
    return Cross((name,), "one value per joint of the robot", test)


def command_interface(flat: dict[str, Any], joint_names: Iterable[str]) -> CommandInterface:
    """How commands travel, from a node's ``command_interface``, ``command_topic`` and ``joints``."""
    return CommandInterface.of(flat["command_interface"], flat["command_topic"], flat["joints"], list(joint_names))


def _joints_of_robot(flat, joints) -> None:
    command_interface(flat, joints)


#: Rules over several /plant parameters (or one and the robot), checked at start-up and on every change.
PLANT_CROSS = (
    Cross(("integration_step", "control_period"), "integration_step <= control_period", _step_within_period),
    Cross(("engine",), "mujoco only where the mujoco package is installed", _engine_installed),
    Cross(("mjcf_file",), "an existing file, or empty", _mjcf_exists),
    Cross(("command_interface", "mode"), "ros2_control only in mode realtime", _interface_fits_mode),
    Cross(("joints", "command_interface"), "the robot's controlled joints, each once", _joints_of_robot),
    _one_per_joint("initial_positions"),
    Cross(tuple(n for n in PLANT if n.startswith("sensor.")), "one value per joint or one for all (the encoder "
          "model of arm/sensors.py)", lambda flat, joints: sensor_from_params(flat, list(joints))),
    Cross(tuple(n for n in FAULT if n.startswith(("fault.", "fault2."))),
          "fault.joint and fault2.joint joints of the robot, not the same one while both are enabled; "
          "fault2.joint named when fault2.enabled; rho(t) < 1 (Eq. 2); an intermittent fault's duty > 0",
          lambda flat, joints: fault_from_params(flat, list(joints))),
    Cross(("uncertainty.coulomb", "uncertainty.viscous"), "one value per joint or one for all (Eq. 46)",
          lambda flat, joints: uncertainty_from_params(flat, len(joints))),
)
#: Rules over several /controller parameters: the command interface's joints (the gains: :func:`check_controller`).
CONTROLLER_CROSS = (
    Cross(("joints", "command_interface"), "the robot's controlled joints, each once", _joints_of_robot),
)


def _horizon_covers(flat, _joints) -> None:
    if flat["horizon"] < 2 * flat["control_period"]:
        raise ParamError("horizon", flat["horizon"], f">= 2 control periods ({2 * flat['control_period']:g} s)")


TRAJECTORY_CROSS = (
    Cross(("horizon", "control_period"), "horizon >= 2 control periods", _horizon_covers),
    Cross(("trajectory.amplitude", "trajectory.offset"), "one value per joint or one for all (Eq. 45)",
          lambda flat, joints: trajectory_from_params(flat, len(joints))),
)
CROSS: dict[str, tuple[Cross, ...]] = {"plant": PLANT_CROSS, "controller": CONTROLLER_CROSS,
                                       "trajectory": TRAJECTORY_CROSS}


def check_cross(node: str, flat: dict[str, Any], joint_names: Iterable[str]) -> None:
    """Every rule over several of ``node``'s parameters (``flat``: all of them) for the robot's joints."""
    joints = list(joint_names)
    for rule in CROSS.get(node, ()):
        rule.test(flat, joints)


# ----- the checks -----------------------------------------------------------------------------------
def check_plant(flat: dict[str, Any], joint_names: list[str], names: Iterable[str] | None = None,
                now: float = 0.0) -> tuple:
    """Every /plant value (or those in ``names``) and every rule over several (:data:`PLANT_CROSS`);
    returns the (faults, uncertainty) they describe."""
    check(PLANT_RULES, flat, names)
    check_cross("plant", flat, joint_names)
    return fault_from_params(flat, joint_names, now=now), uncertainty_from_params(flat, len(joint_names))


def check_controller(flat: dict[str, Any], n: int, names: Iterable[str] | None = None,
                     joint_names: list[str] | None = None, laws: Iterable[str] | None = None) -> None:
    """Every /controller value: the rules above, the law's name, the gains of the active law and of every
    law in ``laws`` (default: of every law a name in ``names`` belongs to; every law when both are None)
    against the arm's ``n`` joints, and (given the robot's ``joint_names``) the command interface's joints.
    An inactive law's gains are checked when they are given or set, not its defaults, which may be for
    another arm (a law with no gains for this robot is refused when it is chosen)."""
    names = None if names is None else list(names)
    check(CONTROLLER_RULES, flat, names)
    if joint_names is not None:
        check_cross("controller", flat, joint_names)
    law = flat.get("control_law")
    if law not in LAWS:
        raise ParamError("control_law", law, f"a known control law; valid laws: {', '.join(LAWS)}")
    if laws is None:
        laws = LAWS if names is None else {name.partition(".")[0] for name in names}
    for name in [law, *(x for x in laws if x in LAWS and x != law)]:   # a bad gain: refused when set, not used
        try:
            gains_for(name, flat, n)
        except GainError as exc:
            raise ParamError(name, None, "gains its rules allow", f"refused: {exc}") from None


def check_trajectory(flat: dict[str, Any], n: int) -> None:
    """Every /trajectory value: the rules above and the Eq. 45 shape they describe."""
    check(TRAJECTORY_RULES, flat)
    check_cross("trajectory", flat, [str(i) for i in range(n)])


# ----- names and types ------------------------------------------------------------------------------
def known_parameters() -> set[str]:
    """Every name a ``--set`` may give: the parameters of /plant, /controller, /trajectory and /link."""
    names = set(ROS_BUILTIN)
    for node in ("plant", "controller", "trajectory", "link"):
        names.update(NODES[node].table())
    return names


def check_params_file(path: str | Path | None) -> None:
    """Every name in a parameter file's ``/**`` section is a parameter of some node, every name in a
    node's own section one of that node's, each of its type: an unknown name is refused as ``--set``
    refuses it (with the closest valid names), not silently ignored. Sections of other nodes are
    theirs (ROS applies them to a node of that name)."""
    label = str(path) if path else "config/paper.yaml"
    for section, flat in params_file_sections(path).items():
        node = section.strip("/")
        if section == "/**":
            defaults = {k: v for n in NODES.values() for k, v in n.defaults().items()}
        elif node in NODES:
            defaults = NODES[node].defaults()
        else:
            continue
        known = set(defaults) | set(ROS_BUILTIN)
        for name, value in flat.items():
            if name not in known:
                raise unknown_param(name, f"{label}: section {section}: "
                                    + unknown_message(name, known, "any node" if section == "/**" else section))
            if name in defaults:
                try:
                    check_type(name, value, defaults[name])
                except ParamError as exc:
                    raise ParamError(exc.name, exc.value, f"{exc.allowed} (in {label}, section {section})") from None


def all_defaults() -> dict[str, Any]:
    """Every node's defaults in one dict (a name two nodes share has one type)."""
    out: dict[str, Any] = {}
    for node in ("link", "trajectory", "controller", "plant"):
        out.update(NODES[node].defaults())
    return out


def _type_name(value: Any) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "double"
    if isinstance(value, str):
        return "string"
    if isinstance(value, (list, tuple)):
        return f"{_type_name(value[0]) if value else 'double'} array"
    return type(value).__name__


def gain_rule(name: str) -> Rule:
    """A law's gain ``LAW.GAIN`` declared from its dataclass field: meaning, shape (per joint or scalar) and
    the executable test of :func:`ftc_ros.laws.base.gain_ok`, which :func:`~ftc_ros.laws.base.build_gains` shares."""
    law, _, gain = name.partition(".")
    meta = next(f.metadata for f in dataclasses.fields(LAWS[law].Gains) if f.name == gain)
    return Rule(gain_allowed(meta), lambda x: gain_ok(meta, x), f"{law}: {meta.get('doc', '')}")


def unknown_message(name: str, known: Iterable[str], where: str = "ftc_ros") -> str:
    """The refusal of a name no node declares, with the closest valid ones."""
    close = difflib.get_close_matches(name, list(known), n=3, cutoff=0.6)
    hint = f"; did you mean {' or '.join(close)}?" if close else ""
    return f"unknown parameter {name!r} (not a parameter of {where}){hint}"


def check_known(names: Iterable[str], values: dict[str, Any] | None = None) -> None:
    """Raise ValueError for the first name that no node declares, with the closest valid names, and
    (given ``values``) for a value of the wrong type."""
    known = known_parameters()
    defaults = all_defaults() if values else {}
    for name in names:
        if name not in known:
            raise unknown_param(name, unknown_message(name, known) + " (see `ftc-ros param describe NODE NAME`)")
        if values and name in defaults:
            check_type(name, values[name], defaults[name])


_KIND_WORDS = {"bool": "true or false (a YAML boolean)", "integer": "an integer", "double": "a number",
               "string": "a string"}


def type_ok(value: Any, default: Any) -> bool:
    """Whether ``value`` has the type of the parameter whose default is ``default`` (an integer is
    taken for a double, as the nodes take it; a bool is never a number)."""
    kind = _type_name(default)
    if kind.endswith(" array"):
        element = kind.removesuffix(" array")
        sample = {"bool": True, "integer": 1, "double": 1.0, "string": ""}.get(element, 1.0)
        return isinstance(value, (list, tuple)) and all(type_ok(v, sample) for v in value)
    if kind == "bool":
        return isinstance(value, bool)
    if kind == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == "double":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if kind == "string":
        return isinstance(value, str)
    return True


def check_type(name: str, value: Any, default: Any) -> None:
    """Raise ValueError, in the nodes' words, for a value of the wrong type (``'false'`` for a bool)."""
    if not type_ok(value, default):
        kind = _type_name(default)
        words = _KIND_WORDS.get(kind, f"a list of {kind.removesuffix(' array')} values" if kind.endswith(" array")
                                else kind)
        raise ParamError(name, value, words)


def check_events(events) -> None:
    """Each scheduled event names a parameter its node declares, that may change while running,
    with a value of its type (the values themselves: :func:`ftc_ros.run.scenario.events_from_params`)."""
    for e in events:
        params = node_params(e.node)
        defaults = params.defaults()
        if e.name not in defaults:
            raise EventError(f"--event {e.text()}: " + unknown_message(e.name, defaults, e.node))
        if e.name in params.read_only or params.read_only == ("*",):
            raise EventError(f"--event {e.text()}: {e.node} {e.name} is read-only: it cannot change while running")
        try:
            check_type(e.name, e.value, defaults[e.name])
        except ValueError as exc:
            raise EventError(f"--event {e.text()}: {exc}") from None

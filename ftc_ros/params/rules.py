"""One rule per node parameter, in one place: checked at start-up and at run time alike.

A rule says what is allowed in words (the text of the refusal) and checks a value. The fault,
uncertainty, trajectory and gain parameters are checked by building the core objects they
describe (:mod:`ftc_ros.run.scenario`, :mod:`ftc_ros.laws`), which raise with a reason; this module
covers the rest and puts all of it behind :func:`check_plant`, :func:`check_controller` and
:func:`check_trajectory`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..arm.resources import EXAMPLE_ROBOTS
from ..arm.sensors import sensor_from_params
from ..laws import LAWS, GainError, gains_for
from ..run.scenario import fault_from_params, trajectory_from_params, uncertainty_from_params
from ..wire.topics import RUN_TOPICS


class ParamError(ValueError):
    """A parameter value that is not allowed: names the parameter, the value and what is allowed."""

    def __init__(self, name: str, value: Any, allowed: str):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"parameter {name} = {value!r} is not allowed: {name} must be {allowed}")


@dataclass(frozen=True)
class Rule:
    """What a parameter may hold: ``allowed`` (words), ``check`` (value -> bool), ``doc`` and unit."""

    allowed: str
    check: Callable[[Any], bool]
    doc: str = ""
    unit: str = ""


def _number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def at_least(lo: float, doc: str = "", unit: str = "", strict: bool = False, hi: float = 1e9) -> Rule:
    """A finite number >= lo (> lo with ``strict``) and <= hi (default 1e9: no overflow downstream)."""
    word = ">" if strict else ">="
    return Rule(f"a finite number {word} {lo:g} and <= {hi:g}",
                lambda x: _number(x) and (x > lo if strict else x >= lo) and x <= hi, doc, unit)


def integer_at_least(lo: int, doc: str = "") -> Rule:
    return Rule(f"an integer >= {lo}", lambda x: isinstance(x, int) and not isinstance(x, bool) and x >= lo, doc)


def choice(options: Iterable[str], doc: str = "") -> Rule:
    options = tuple(options)
    return Rule(f"one of {', '.join(options)}", lambda x: x in options, doc)


def boolean(doc: str = "") -> Rule:
    return Rule("true or false", lambda x: isinstance(x, bool), doc)


def text(doc: str = "") -> Rule:
    return Rule("a string", lambda x: isinstance(x, str), doc)


def existing_file_or_empty(doc: str = "") -> Rule:
    return Rule(f"the path of an existing URDF, a robot name ({', '.join(EXAMPLE_ROBOTS)}: example-robot-data), "
                "or empty: the packaged arm",
                lambda x: isinstance(x, str) and (x == "" or x in EXAMPLE_ROBOTS or Path(x).is_file()), doc)


def finite_vector(doc: str = "", unit: str = "") -> Rule:
    return Rule("a list of finite numbers, one per joint",
                lambda x: isinstance(x, (list, tuple)) and len(x) > 0 and all(_number(v) for v in x), doc, unit)


def check(rules: dict[str, Rule], flat: dict[str, Any], names: Iterable[str] | None = None) -> None:
    """Raise :class:`ParamError` for the first value in ``names`` (default: all) that breaks its rule."""
    for name in rules if names is None else names:
        rule = rules.get(name)
        if rule is not None and name in flat and not rule.check(flat[name]):
            raise ParamError(name, flat[name], rule.allowed)


PRIORITY = Rule("an integer in 0..99", lambda x: isinstance(x, int) and not isinstance(x, bool) and 0 <= x <= 99,
                "SCHED_FIFO priority of the process in realtime runs (as ros2_control's); a lockstep run takes "
                "normal priority; 0 = normal scheduling")

PLANT_RULES: dict[str, Rule] = {
    "mode": choice(("lockstep", "realtime"), "lockstep: one period per answered state; realtime: wall clock"),
    "duration": at_least(0.0, "sim time after which the node exits with code 0; 0 = run until stopped", "s"),
    "control_period": at_least(0.0, "control period: the command is held over it", "s", strict=True),
    "integration_step": at_least(0.0, "RK4 step", "s", strict=True),
    "initial_positions": finite_vector("q(0)", "rad"),
    "robot_description_file": existing_file_or_empty("URDF of the arm"),
    "command_timeout": at_least(0.0, "realtime: brake when no command arrived for this long", "s", strict=True,
                                hi=3600.0),
    "wait_for_subscribers": integer_at_least(0, "start only when /joint_states has this many subscribers"),
    "republish_period": at_least(0.01, "lockstep: wall time after which an unanswered state is re-sent and "
                                       "the stall reported", "s", hi=3600.0),
    "clock_period": at_least(0.0, "sim time between /clock messages; 0 = every control period", "s", hi=3600.0),
    "thread_priority": PRIORITY,
    "realtime_policy": choice(("slip", "catch_up"), "realtime, after a stall of the plant itself: slip = step one "
                                                    "period and let sim time fall behind the wall clock; catch_up = "
                                                    "integrate every missed period under the held command"),
    "summary_file": text("write the run summary (JSON) here, every wall second and at the end; empty: none"),
    "safety.position_margin": at_least(0.0, "brake when a joint passes its URDF limit by more than this", "rad",
                                       strict=True),
    "safety.velocity_factor": at_least(1.0, "brake when a joint's speed exceeds this times its URDF limit"),
    "wait_for_recorder": boolean("lockstep: do not run more than recorder_lead periods ahead of a recorder on the "
                                 "graph (/recorder/progress): every message of the run is in the bag"),
    "recorder_lead": Rule("an integer in 1..1000", lambda x: isinstance(x, int) and not isinstance(x, bool)
                          and 1 <= x <= 1000, "lockstep: periods the plant may run ahead of the recorder"),
    "max_real_time_factor": at_least(0.0, "lockstep: sim time advances at most this many times wall time (like "
                                          "Gazebo's real-time factor); 0 = as fast as possible", hi=1e6),
    "fault.onset_mode": choice(("absolute", "relative"), "absolute: onset = fault.onset; relative: onset = now + "
                                                         "fault.onset, when set"),
    "actuator.saturate": boolean("saturate the delivered torque at actuator.effort_limits"),
    "actuator.effort_limits": Rule("a list of numbers in [0, 1e9] (one per joint, or one for all; 0: the URDF's "
                                   "limit)", lambda x: isinstance(x, (list, tuple)) and len(x) > 0 and all(
                                       _number(v) and 0 <= v <= 1e9 for v in x), "effort limit per joint", "Nm"),
}

CONTROLLER_RULES: dict[str, Rule] = {
    "control_period": at_least(0.0, "control period the law is designed for", "s", strict=True),
    "robot_description_file": existing_file_or_empty("URDF of the arm"),
    "switch_blend_time": at_least(0.0, "on a law switch, the torque is blended from the old to the new law over "
                                       "this time", "s", hi=3600.0),
    "publish_signals": boolean("publish the law's internal signals on /controller/..."),
    "signal_decimation": integer_at_least(1, "publish the signals every N-th step (10: 100 Hz at 1 ms)"),
    "thread_priority": PRIORITY,
    "max_effort": at_least(0.0, "refuse the law's own output beyond this |torque| (and any non-finite one): "
                                "publish nothing, say so", "Nm", strict=True),
    "detection.enabled": boolean("fault detection from the law's estimate, on /controller/diagnostics"),
    "detection.observer_threshold": at_least(0.0, "AFTC: |M phi_hat| above this is a fault", "Nm", strict=True),
    "detection.nn_threshold": at_least(0.0, "NN-S-TSMC: |zeta_hat| above this is a fault", "Nm", strict=True),
    "detection.hold_time": at_least(0.0, "for at least this long", "s", hi=3600.0),
}

TRAJECTORY_RULES: dict[str, Rule] = {
    "control_period": at_least(0.0, "spacing of the reference samples", "s", strict=True),
    "horizon": at_least(0.0, "seconds of reference in each /reference message", "s", strict=True),
    "robot_description_file": existing_file_or_empty("URDF of the arm"),
}


def topic_list(doc: str = "") -> Rule:
    """A list of the run's topics (:data:`ftc_ros.wire.topics.RUN_TOPICS`)."""
    return Rule(f"a list of the run's topics ({', '.join(RUN_TOPICS)})",
                lambda x: isinstance(x, (list, tuple)) and all(t in RUN_TOPICS for t in x), doc)


def seconds_in(lo: float, hi: float, doc: str) -> Rule:
    """A wall-clock period in (lo, hi] seconds."""
    return Rule(f"a number of seconds in ({lo:g}, {hi:g}]", lambda x: _number(x) and lo < x <= hi, doc, "s")


def strings(doc: str = "") -> Rule:
    return Rule("a list of strings", lambda x: isinstance(x, (list, tuple)) and all(isinstance(v, str) for v in x),
                doc)


#: /recorder (``recorder_node``): what ``ros2 bag record`` would take, and the ready handshake.
RECORDER_RULES: dict[str, Rule] = {
    "output": text("bag directory (default bag_<date>_<time>)"),
    "topics": topic_list("topics to record"),
    "metadata_file": text("YAML of extra run metadata to store (empty: none)"),
    "parameter_nodes": strings("nodes whose parameters are stored in the bag"),
    "ready_file": text("written (a line per topic, then `node NAME` per node on the graph) once this recorder has "
                       "seen a publisher of every ready_topics topic for 1 s: a launcher starts the plant after it, "
                       "so that no sample is lost to discovery (empty: none)"),
    "ready_topics": strings("topics whose publishers must be seen before ready_file is written"),
    "chunk_size": integer_at_least(1024, "bytes of messages per MCAP chunk"),
    "batch_period": seconds_in(0.0, 10.0, "wall s between drains of the queues"),
    "flush_period": seconds_in(0.0, 10.0, "wall s between writes of the chunk in progress to disk (what a kill "
                                          "may lose)"),
    "queue_depth": integer_at_least(1, "messages each topic's reliable queue holds between drains"),
}

#: /foxglove (``foxglove_node``): the live view.
FOXGLOVE_RULES: dict[str, Rule] = {
    "port": Rule("an integer in 0..65535", lambda x: isinstance(x, int) and not isinstance(x, bool)
                 and 0 <= x <= 65535, "WebSocket port (foxglove_bridge's default 8765; 0: any free port, logged)"),
    "host": text("address to listen on (127.0.0.1: this machine only; 0.0.0.0: the network)"),
    "topics": topic_list("topics to serve (besides the derived /tf and /tf_static)"),
    "parameter_nodes": strings("nodes whose parameters Foxglove's Parameters panel lists and sets"),
    "drain_period": seconds_in(0.0, 10.0, "wall s between drains of the subscriptions"),
    "queue_depth": integer_at_least(1, "messages each subscription holds between drains"),
    "backlog": integer_at_least(1, "messages buffered per client; a slow client loses its oldest, the graph never "
                                   "waits"),
}


def check_plant(flat: dict[str, Any], joint_names: list[str], names: Iterable[str] | None = None,
                now: float = 0.0) -> tuple:
    """Every /plant value (or those in ``names``); returns the (faults, uncertainty) they describe."""
    check(PLANT_RULES, flat, names)
    sensor_from_params(flat, joint_names)   # refused even while switched off
    if flat.get("integration_step", 0) > flat.get("control_period", math.inf):
        raise ParamError("integration_step", flat["integration_step"], "<= control_period")
    if "initial_positions" in flat and len(flat["initial_positions"]) != len(joint_names):
        raise ParamError("initial_positions", flat["initial_positions"], f"{len(joint_names)} values, one per joint")
    return fault_from_params(flat, joint_names, now=now), uncertainty_from_params(flat, len(joint_names))


def check_controller(flat: dict[str, Any], n: int, names: Iterable[str] | None = None) -> None:
    """Every /controller value: the rules above, the law's name and every law's gains."""
    check(CONTROLLER_RULES, flat, names)
    law = flat.get("control_law")
    if law not in LAWS:
        raise ParamError("control_law", law, f"a known control law; valid laws: {', '.join(LAWS)}")
    for name in LAWS:   # inactive laws too: a bad gain is refused when it is set, not when it is used
        try:
            gains_for(name, flat, n)
        except GainError as exc:
            raise ValueError(f"refused: {exc}") from None


def check_trajectory(flat: dict[str, Any], n: int) -> None:
    """Every /trajectory value: the rules above and the Eq. 45 shape they describe."""
    check(TRAJECTORY_RULES, flat)
    if flat["horizon"] < 2 * flat["control_period"]:
        raise ParamError("horizon", flat["horizon"], f">= 2 control periods ({2 * flat['control_period']:g} s)")
    trajectory_from_params(flat, n)


def describe(rules: dict[str, Rule], name: str) -> str:
    """One help line: meaning, unit and what is allowed."""
    rule = rules.get(name)
    if rule is None:
        return ""
    unit = f" [{rule.unit}]" if rule.unit else ""
    return f"{rule.doc}{unit}; {rule.allowed}"

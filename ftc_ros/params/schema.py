"""Every node's parameters, without ROS: names, defaults, read-only flags and help text.

The nodes declare exactly these; ``ftc-ros simulate``/``experiment`` refuse a ``--set`` of any
other name (with the closest valid ones); ``<node> --help`` and ``ftc-ros param describe`` print
them. Defaults come from the packaged ``config/paper.yaml`` (the paper's scenario); a law found
through the ``ftc_ros.laws`` entry points that the file does not mention gets its gains' own
defaults.
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from ..arm.sensors import DEFAULTS as SENSOR_DEFAULTS
from ..laws import LAWS, law_class
from ..laws.detection import DEFAULTS as DETECTION_DEFAULTS
from ..run.events import EventError
from ..run.link import DEFAULTS as LINK_DEFAULTS
from ..run.plant_run import SafeRange
from ..run.scenario import load_params_file
from ..wire.topics import RUN_TOPICS
from .rules import CONTROLLER_RULES, FOXGLOVE_RULES, PLANT_RULES, RECORDER_RULES, TRAJECTORY_RULES, Rule

PLANT_EXTRA = {
    "mode": "lockstep",
    "robot_description_file": "",
    "command_timeout": 0.05,
    "wait_for_subscribers": 0,
    "republish_period": 0.2,
    "clock_period": 0.01,
    "thread_priority": 50,
    "realtime_policy": "slip",
    "summary_file": "",
    "safety.position_margin": SafeRange.POSITION_MARGIN,
    "safety.velocity_factor": SafeRange.VELOCITY_FACTOR,
    "wait_for_recorder": True,
    "recorder_lead": 200,
    "max_real_time_factor": 0.0,
    "fault.onset_mode": "absolute",
    "actuator.saturate": False,
    "actuator.effort_limits": [0.0],
    **SENSOR_DEFAULTS,
    "events": [""],
}
PLANT_READ_ONLY = ("mode", "control_period", "integration_step", "initial_positions", "robot_description_file",
                   "summary_file", "thread_priority", "realtime_policy", "wait_for_recorder", "recorder_lead",
                   "events")
CONTROLLER_EXTRA = {"robot_description_file": "", "switch_blend_time": 0.1, "publish_signals": True,
                    "signal_decimation": 10, "max_effort": 1.0e6, "thread_priority": 50, **DETECTION_DEFAULTS,
                    "events": [""]}
CONTROLLER_READ_ONLY = ("control_period", "robot_description_file", "thread_priority", "events")
TRAJECTORY_EXTRA = {"horizon": 0.2, "robot_description_file": "", "events": [""]}
RECORDER_DEFAULTS = {"output": "", "topics": list(RUN_TOPICS), "metadata_file": "",
                     "parameter_nodes": ["/plant", "/controller", "/trajectory"], "ready_file": "",
                     "ready_topics": [""], "chunk_size": 128 * 1024, "batch_period": 0.05, "flush_period": 0.5,
                     "queue_depth": 5000}
FOXGLOVE_DEFAULTS = {"port": 8765, "host": "127.0.0.1", "topics": list(RUN_TOPICS),
                     "parameter_nodes": ["/plant", "/controller"], "drain_period": 0.02, "queue_depth": 2000,
                     "backlog": 1024}
#: Parameters every rclpy node has; a ``--set`` of them is passed on, not refused.
ROS_BUILTIN = ("use_sim_time",)


def packaged_defaults(prefixes: Iterable[str] = (), names: Iterable[str] = ()) -> dict[str, Any]:
    """Defaults from the packaged config/paper.yaml: keys under ``prefixes`` plus ``names``."""
    flat = load_params_file()
    prefixes, names = tuple(prefixes), set(names)
    return {k: v for k, v in flat.items() if k in names or any(k.startswith(p + ".") for p in prefixes)}


def plant_defaults() -> dict[str, Any]:
    base = packaged_defaults(prefixes=("fault", "uncertainty"),
                             names=("control_period", "integration_step", "duration", "initial_positions"))
    return {**base, **PLANT_EXTRA}


def law_defaults(name: str) -> dict[str, Any]:
    """``{law.gain: default}`` of a registered law, from its gains dataclass (vectors as lists)."""
    out = {}
    for f in dataclasses.fields(law_class(name).Gains):
        value = f.default
        out[f"{name}.{f.name}"] = [float(v) for v in value] if isinstance(value, tuple) else value
    return out


def controller_defaults() -> dict[str, Any]:
    packaged = packaged_defaults(prefixes=tuple(LAWS), names=("control_law", "control_period"))
    gains = {}
    for law in LAWS:   # the packaged values (in the file's order), then the law's own defaults
        own = law_defaults(law)
        gains.update({k: v for k, v in packaged.items() if k in own})
        gains.update({k: v for k, v in own.items() if k not in gains})
    return {"control_law": packaged["control_law"], "control_period": packaged["control_period"], **gains,
            **CONTROLLER_EXTRA}


def trajectory_defaults() -> dict[str, Any]:
    return {**packaged_defaults(prefixes=("trajectory",), names=("control_period",)), **TRAJECTORY_EXTRA}


# What the fault, uncertainty and trajectory parameters mean. Their values are checked by building
# the core objects they describe (scenario.py), so these rules only carry the words.
_ANY = lambda _x: True  # noqa: E731
_SIGNAL_DOCS = {
    "form": ("sine or constant", "value(t) = offset + amplitude sin(omega (t - t0) + phase), or offset", ""),
    "offset": ("a finite number", "offset of the signal", ""),
    "amplitude": ("a finite number", "amplitude of the signal", ""),
    "omega": ("a finite number", "angular frequency of the signal", "rad/s"),
    "phase": ("a finite number", "phase of the signal", "rad"),
    "time_origin": ("absolute or onset", "t0 of the signal: 0 (absolute) or the fault's onset", ""),
}
DESCRIBED: dict[str, Rule] = {
    "duration": PLANT_RULES["duration"],
    "fault.enabled": Rule("true or false", _ANY, "the actuator fault of Eq. 2 on or off"),
    "fault.joint": Rule("a joint name of the URDF (joint2) or its 1-based number", _ANY, "the faulty joint"),
    "fault.onset": Rule("a finite number", _ANY, "time t_f from which the fault acts (Eq. 55)", "s"),
    "uncertainty.enabled": Rule("true or false", _ANY, "the uncertainty Xi of Eq. 46 on or off"),
    "uncertainty.coulomb": Rule("a list of finite numbers, one per joint", _ANY,
                                "Coulomb friction of Eq. 46: Xi_i += coulomb_i sgn(q_i)", "Nm"),
    "uncertainty.viscous": Rule("a list of finite numbers, one per joint", _ANY,
                                "viscous friction of Eq. 46: Xi_i += viscous_i q_dot_i", "Nm s/rad"),
    "trajectory.amplitude": Rule("a list of finite numbers, one per joint", _ANY, "A of Eq. 45 per joint", "rad"),
    "trajectory.omega": Rule("a finite number", _ANY, "omega of Eq. 45", "rad/s"),
    "trajectory.offset": Rule("a list of finite numbers, one per joint", _ANY, "c of Eq. 45 per joint", "rad"),
}
DESCRIBED["events"] = Rule("a list of T:NODE:NAME=VALUE strings", _ANY,
                           "changes scheduled at sim times (--event): the node applies its own at the first control "
                           "period whose time is >= T")
DESCRIBED.update({
    "sensor.enabled": Rule("true or false", _ANY, "encoder faults and noise on /joint_states as the controller sees "
                                                  "it (the truth on /plant/true_joint_states)"),
    "sensor.joint": Rule("a joint name, its 1-based number, or all", _ANY, "the joints the encoder model acts on"),
    "sensor.onset": Rule("a finite number", _ANY, "time from which bias, drift and stuck-at act (noise: always)", "s"),
    "sensor.noise_sd": Rule("a finite number >= 0", _ANY, "Gaussian noise on q", "rad"),
    "sensor.velocity_noise_sd": Rule("a finite number >= 0", _ANY, "Gaussian noise on q_dot", "rad/s"),
    "sensor.bias": Rule("a finite number", _ANY, "constant offset of q", "rad"),
    "sensor.drift": Rule("a finite number", _ANY, "offset of q growing from the onset", "rad/s"),
    "sensor.stuck": Rule("true or false", _ANY, "from the onset, q frozen at its value then (q_dot 0)"),
    "sensor.dropout": Rule("a probability in [0, 1]", _ANY, "a sample lost: the controller keeps the last one"),
    "sensor.seed": Rule("an integer >= 0", _ANY, "seed of the draws (sample k: generator (seed, k))"),
})
for _part, _what in (("rho", "loss of effectiveness rho(t) of Eq. 2, < 1"), ("bias", "bias f(t) of Eq. 2 [Nm]")):
    for _key, (_allowed, _doc, _unit) in _SIGNAL_DOCS.items():
        DESCRIBED[f"fault.{_part}.{_key}"] = Rule(_allowed, _ANY, f"{_what}: {_doc}", _unit)


@dataclass(frozen=True)
class NodeParams:
    """One node's parameters: ``defaults()``, the read-only names and the rules that describe them."""

    node: str
    defaults: Callable[[], dict[str, Any]]
    read_only: tuple[str, ...]
    rules: dict[str, Rule]

    def describe(self, name: str, defaults: dict[str, Any] | None = None) -> dict[str, Any]:
        """Like ``ros2 param describe``: type, default, read-only, meaning, unit and what is allowed
        (``defaults``: this node's, when the caller has them already)."""
        defaults = self.defaults() if defaults is None else defaults
        if name not in defaults:
            raise ValueError(unknown_message(name, defaults, f"/{self.node}"))
        rule = self.rules.get(name) or DESCRIBED.get(name) or _gain_rule(name)
        value = defaults[name]
        return {"node": f"/{self.node}", "name": name, "type": _type_name(value), "default": value,
                "read_only": name in self.read_only or self.read_only == ("*",),
                "doc": rule.doc if rule else "", "unit": rule.unit if rule else "",
                "allowed": rule.allowed if rule else ""}

    def docs(self) -> dict[str, str]:
        """One help line per parameter: meaning [unit]; allowed; read-only."""
        out, defaults = {}, self.defaults()   # one read of the parameter file, not one per parameter
        for name in defaults:
            d = self.describe(name, defaults)
            unit = f" [{d['unit']}]" if d["unit"] else ""
            ro = "; read-only" if d["read_only"] else ""
            out[name] = f"{d['doc']}{unit}; {d['allowed']}{ro}".strip("; ")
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


def _gain_rule(name: str) -> Rule | None:
    """A law's gain described from its dataclass field (meaning, per joint or scalar, rule)."""
    law, _, gain = name.partition(".")
    if law not in LAWS:
        return None
    for f in dataclasses.fields(LAWS[law].Gains):
        if f.name == gain:
            meta = f.metadata
            rule = meta.get("rule", "")
            words = {"positive": "> 0", "nonnegative": ">= 0", "unit_open": "in (0, 1)",
                     "unit_halfopen": "in [0, 1)", "order": "an integer in 1..12",
                     "choice": "one of " + ", ".join(meta.get("choices", ()))}.get(rule, rule)
            shape = "per joint (a list, or one value for every joint)" if meta.get("vector") else "a scalar"
            return Rule(f"{shape}, {words}", _ANY, f"{law}: {meta.get('doc', '')}")
    return None


def _controller_rules() -> dict[str, Rule]:
    law = Rule("one of " + ", ".join(LAWS), _ANY, "the active control law (changeable at run time)")
    return {**CONTROLLER_RULES, "control_law": law}


def link_defaults() -> dict[str, Any]:
    return {**packaged_defaults(names=("control_period",)), **LINK_DEFAULTS}


DESCRIBED.update({
    "link.mode": Rule("lockstep or realtime", _ANY, "lockstep: delays in control periods (deterministic); realtime: "
                                                    "in seconds, with jitter, duplication and reordering"),
    "link.state_delay_periods": Rule("an integer in 0..10000", _ANY, "lockstep: the controller sees state k - this"),
    "link.command_delay_periods": Rule("an integer in 0..10000", _ANY, "lockstep: the plant applies command k - this"),
    "link.state_drop": Rule("a probability in [0, 1]", _ANY, "a state lost (the controller keeps the last)"),
    "link.command_drop": Rule("a probability in [0, 1]", _ANY, "a command lost (the plant keeps the last)"),
    "link.seed": Rule("an integer in 0..10000", _ANY, "seed of the link's draws"),
    "link.state_delay": Rule("a delay in [0, 10]", _ANY, "realtime: delay of /joint_states", "s"),
    "link.command_delay": Rule("a delay in [0, 10]", _ANY, "realtime: delay of /joint_commands", "s"),
    "link.jitter": Rule("a delay in [0, 10]", _ANY, "realtime: extra uniform delay in [0, jitter]", "s"),
    "link.duplicate": Rule("a probability in [0, 1]", _ANY, "realtime: a message sent twice"),
    "link.reorder": Rule("a probability in [0, 1]", _ANY, "realtime: a message swapped with the next"),
})

NODES: dict[str, NodeParams] = {
    "plant": NodeParams("plant", plant_defaults, PLANT_READ_ONLY, PLANT_RULES),
    "trajectory": NodeParams("trajectory", trajectory_defaults, ("*",), TRAJECTORY_RULES),
    "link": NodeParams("link", link_defaults, ("control_period", "link.mode"), {}),
    "recorder": NodeParams("recorder", lambda: dict(RECORDER_DEFAULTS), ("*",), RECORDER_RULES),
    "foxglove": NodeParams("foxglove", lambda: dict(FOXGLOVE_DEFAULTS), ("*",), FOXGLOVE_RULES),
}


def node_params(node: str) -> NodeParams:
    """The parameters of ``/plant``, ``/controller``, ``/trajectory``, ``/link``, ``/recorder`` or
    ``/foxglove`` (with or without the slash): one table per node, from which the nodes declare, check
    and describe them."""
    name = node.strip("/")
    if name == "controller":
        return NodeParams("controller", controller_defaults, CONTROLLER_READ_ONLY, _controller_rules())
    if name not in NODES:
        raise ValueError(f"no parameters known for node {node!r}; nodes: /plant, /controller, /trajectory, /link, "
                         "/recorder, /foxglove")
    return NODES[name]


def known_parameters() -> set[str]:
    """Every name a ``--set`` may give: the parameters of /plant, /controller and /trajectory."""
    names = set(ROS_BUILTIN)
    for node in ("plant", "controller", "trajectory", "link"):
        names.update(node_params(node).defaults())
    return names


def unknown_message(name: str, known: Iterable[str], where: str = "ftc_ros") -> str:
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
            raise ValueError(unknown_message(name, known) + " (see `ftc-ros param describe NODE NAME`)")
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
        raise ValueError(f"parameter {name} = {value!r} is not allowed: {name} must be {words}")


def all_defaults() -> dict[str, Any]:
    """Every node's defaults in one dict (a name two nodes share has one type)."""
    out: dict[str, Any] = {}
    for node in ("link", "trajectory", "controller", "plant"):
        out.update(node_params(node).defaults())
    return out


def check_events(events) -> None:
    """Each scheduled event names a parameter its node declares, that may change while running,
    with a value of its type (the values themselves: :func:`ftc_ros.run.scenario.check_event_values`)."""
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

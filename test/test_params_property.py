"""Property-based tests (hypothesis) of every settable parameter of /plant, /controller and
/trajectory, and of every field of a /joint_commands message, against the real nodes' callbacks.

The nodes are built in this process (real rclpy nodes, their real parameter services' callback);
each parameter gets a few hundred random values, valid and invalid. The oracle below is written
from the README's parameter tables, independently of ftc_ros.rules: 0 crashes, 0 invalid values
accepted, 0 valid values refused, the node's state unchanged after every refusal, every refusal
with a reason.
"""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

rclpy = pytest.importorskip("rclpy")
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.serialization import serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from ftc_ros.cli.graph import DomainLease  # noqa: E402

EXAMPLES = int(os.environ.get("FTC_ROS_HYPOTHESIS_EXAMPLES", "200"))
JOINTS = ["joint1", "joint2", "joint3"]
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                    suppress_health_check=list(HealthCheck))


@pytest.fixture(scope="module")
def ros():
    lease = DomainLease.reserve()   # in-process nodes only, but on a domain of their own all the same
    context = rclpy.Context()
    rclpy.init(args=["--ros-args", "-p", "republish_period:=30.0"], context=context, domain_id=lease.domain)
    yield context
    rclpy.shutdown(context=context)
    lease.release()


def _build(ros, cls):
    """A node in the test's context: every node takes rclpy.node.Node's keyword arguments (NodeOptions)."""
    return cls(context=ros)


def _node_fixture(class_path: str, doc: str = ""):
    """A module-scoped fixture: one node of ``package.module:Class`` in the test's context."""
    module, name = class_path.split(":")

    @pytest.fixture(scope="module")
    def fixture(ros):
        import importlib
        node = _build(ros, getattr(importlib.import_module(module), name))
        yield node
        node.destroy_node()
    fixture.__doc__ = doc
    return fixture


plant = _node_fixture("ftc_ros.nodes.plant_node:PlantNode")
fresh_plant = _node_fixture("ftc_ros.nodes.plant_node:PlantNode",
                            "A plant of its own for the command properties (the parameter properties change it).")
controller = _node_fixture("ftc_ros.nodes.controller_node:ControllerNode")
trajectory = _node_fixture("ftc_ros.nodes.trajectory_node:TrajectoryNode")


# ----- values -----------------------------------------------------------------------------------
floats = st.floats(allow_nan=True, allow_infinity=True)
small = st.one_of(st.floats(-5, 5), st.sampled_from([0.0, -0.0, 0.01, 0.5, 1.0, 1.5, 2.0, 1e-9, -1e-9]))
anything = st.one_of(
    floats, small, st.integers(-10, 10), st.booleans(), st.text(max_size=8),
    st.sampled_from(JOINTS + ["sine", "constant", "absolute", "onset", "relative", "lockstep", "clip",
                              "boundary_layer", "ftsmc", "nn_stsmc", "aftc_stsmc", "pftc_stsmc", "pid"]),
    st.lists(small, min_size=1, max_size=4), st.lists(floats, min_size=1, max_size=4),
    st.lists(st.integers(-3, 3), min_size=1, max_size=4))


def as_parameter(name, value):
    try:
        return Parameter(name, value=value)
    except (TypeError, ValueError, AssertionError):
        return None


def type_ok(default, value) -> bool:
    """ROS parameters keep the type of their default (declared statically); an integer (array) is taken
    for a double (array), as ``ros2 param set NODE fault.onset 6`` users expect."""
    integer = lambda x: isinstance(x, int) and not isinstance(x, bool)  # noqa: E731
    if isinstance(default, bool):
        return isinstance(value, bool)
    if isinstance(default, float):
        return isinstance(value, float) or integer(value)
    if isinstance(default, int):
        return isinstance(value, int) and not isinstance(value, bool)
    if isinstance(default, str):
        return isinstance(value, str)
    if isinstance(default, list):
        kind = type(default[0])
        if kind is float and isinstance(value, list) and value and all(integer(v) for v in value):
            return True
        return isinstance(value, list) and all(type(v) is kind for v in value)
    raise AssertionError(default)


fin = math.isfinite


# ----- the oracle: what the README allows ------------------------------------------------------
def signal_ok(merged, prefix) -> bool:
    form, origin = merged[f"{prefix}.form"], merged[f"{prefix}.time_origin"]
    numbers = [merged[f"{prefix}.{k}"] for k in ("offset", "amplitude", "omega", "phase")]
    ramp_time = merged[f"{prefix}.ramp_time"]
    return (form in ("constant", "sine", "ramp") and origin in ("absolute", "onset") and all(fin(x) for x in numbers)
            and fin(ramp_time) and ramp_time > 0)


def slot_ok(merged, slot) -> bool:
    """A fault slot's signals valid and its rho below 1 at its largest (sine: offset + |amplitude|; ramp:
    offset + max(amplitude, 0); constant: offset)."""
    form, offset, amplitude = (merged[f"{slot}.rho.{k}"] for k in ("form", "offset", "amplitude"))
    bound = offset + (abs(amplitude) if form == "sine" else max(amplitude, 0.0) if form == "ramp" else 0.0)
    return signal_ok(merged, f"{slot}.rho") and signal_ok(merged, f"{slot}.bias") and bound < 1.0


def second_fault_ok(merged) -> bool:
    """fault2: an empty joint only while off; on, a joint of the arm that fault (if on) does not hold."""
    joint, enabled = merged["fault2.joint"], merged["fault2.enabled"]
    if joint == "":
        return not enabled
    if joint not in JOINTS:
        return False
    return not (enabled and merged["fault.enabled"] and merged["fault.joint"] == joint)


def plant_allows(name, value, current) -> bool:
    merged = {**current, name: value}
    v = value
    simple = {
        "duration": lambda: 0 <= v <= 1e9, "command_timeout": lambda: 0 < v <= 3600,
        "republish_period": lambda: 0.01 <= v <= 3600, "wait_for_subscribers": lambda: v >= 0,
        "clock_period": lambda: 0 <= v <= 3600, "max_real_time_factor": lambda: 0 <= v <= 1e6,
        "safety.position_margin": lambda: 0 < v <= 1e9,
        "safety.velocity_factor": lambda: 1 <= v <= 1e9, "fault.onset_mode": lambda: v in ("absolute", "relative"),
        "fault.enabled": lambda: True, "uncertainty.enabled": lambda: True, "fault.joint": lambda: v in JOINTS,
        "fault.onset": lambda: fin(v), "fault.kind": lambda: v in ("actuator", "free", "locked"),
        "fault.intermittent.period": lambda: fin(v) and 0 <= v <= 1e6,
        "fault.intermittent.duty": lambda: fin(v) and 0 < v <= 1,
        "uncertainty.coulomb": lambda: len(v) in (1, 3) and all(fin(x) for x in v),
        "actuator.saturate": lambda: True,
        "actuator.effort_limits": lambda: len(v) in (1, 3) and all(fin(x) and 0 <= x <= 1e9 for x in v),
        "sensor.enabled": lambda: True, "sensor.stuck": lambda: True, "sensor.joint": lambda: v in JOINTS + ["all"],
        "sensor.onset": lambda: fin(v), "sensor.bias": lambda: fin(v), "sensor.drift": lambda: fin(v),
        "sensor.noise_sd": lambda: fin(v) and v >= 0, "sensor.velocity_noise_sd": lambda: fin(v) and v >= 0,
        "sensor.dropout": lambda: fin(v) and 0 <= v <= 1, "sensor.seed": lambda: v >= 0,
        "sensor.velocity": lambda: v in ("measured", "differentiated"), "sensor.resolution": lambda: fin(v) and v >= 0,
        "uncertainty.viscous": lambda: len(v) in (1, 3) and all(fin(x) for x in v),
    }
    if name in ("fault2.enabled", "fault2.joint"):
        return second_fault_ok(merged)
    second = {"fault2.onset": lambda: fin(v), "fault2.kind": lambda: v in ("actuator", "free", "locked"),
              "fault2.intermittent.period": lambda: fin(v) and 0 <= v <= 1e6,
              "fault2.intermittent.duty": lambda: fin(v) and 0 < v <= 1,
              "fault2.onset_mode": lambda: v in ("absolute", "relative")}
    if name in simple:
        return simple[name]()
    if name in second:
        return second[name]()
    assert name.startswith(("fault.rho.", "fault.bias.", "fault2.rho.", "fault2.bias.")), name
    return slot_ok(merged, name.split(".")[0])


RULES = {
    "positive": lambda a: np.all(a > 0), "nonnegative": lambda a: np.all(a >= 0),
    "unit_open": lambda a: np.all((a > 0) & (a < 1)), "unit_halfopen": lambda a: np.all((a >= 0) & (a < 1)),
    "order": lambda a: np.all((a >= 1) & (a <= 12) & (a == np.round(a))),
}


def gain_ok(field, value) -> bool:
    meta = field.metadata
    if meta["rule"] == "choice":
        return value in meta["choices"]
    arr = np.atleast_1d(np.asarray(value, float))
    if meta["vector"] and arr.size not in (1, 3):
        return False
    if not meta["vector"] and arr.size != 1:
        return False
    return bool(np.all(np.isfinite(arr)) and RULES[meta["rule"]](arr))


def controller_allows(name, value) -> bool:
    from ftc_ros.laws import LAWS
    v = value
    simple = {"control_law": lambda: v in LAWS, "switch_blend_time": lambda: 0 <= v <= 3600,
              "publish_signals": lambda: True, "signal_decimation": lambda: v >= 1,
              "max_effort": lambda: 0 < v <= 1e9, "detection.enabled": lambda: True,
              "detection.observer_threshold": lambda: 0 < v <= 1e9, "detection.nn_threshold": lambda: 0 < v <= 1e9,
              "detection.hold_time": lambda: 0 <= v <= 3600, "detection.settle_time": lambda: 0 <= v <= 3600}
    if name in simple:
        return simple[name]()
    law, gain = name.split(".", 1)
    field = {f.name: f for f in dataclasses.fields(LAWS[law].Gains)}[gain]
    return gain_ok(field, value)


# ----- the properties ---------------------------------------------------------------------------
def node_state(node, names) -> dict:
    return {n: node.get_parameter(n).value for n in names}


def check_set(node, name, value, allows, internal) -> None:
    param = as_parameter(name, value)
    if param is None:
        return
    names = list(node.defaults)
    before, inner = node_state(node, names), internal()
    read_only = node.describe_parameter(name).read_only
    expect = (not read_only and type_ok(node.defaults[name], value) and allows(name, value, before))
    result = node.set_parameters([param])[0]
    assert result.successful == expect, (name, value, result.reason)
    if not result.successful:
        assert result.reason, (name, value)
        assert node_state(node, names) == before and internal() == inner, (name, value)


def plant_internal(node):
    return (id(node.plant.faults), node.plant.uncertainty, node.run.duration_ns, node.run.command_timeout,
            node.loop.wait_for, node.clock_every, node.plant.k)


def settable(defaults_fn, read_only=()):
    return [n for n in defaults_fn() if n not in read_only]


from ftc_ros.nodes.controller_node import controller_defaults  # noqa: E402
from ftc_ros.nodes.plant_node import READ_ONLY, plant_defaults  # noqa: E402
from ftc_ros.nodes.trajectory_node import trajectory_defaults  # noqa: E402


@pytest.mark.parametrize("name", settable(plant_defaults, READ_ONLY) + list(READ_ONLY))
def test_plant_parameter(plant, name):
    default = plant_defaults()[name]

    @SETTINGS
    @given(st.one_of(anything, st.just(default)))
    def prop(value):
        check_set(plant, name, value, lambda n, v, cur: plant_allows(n, v, cur), lambda: plant_internal(plant))
    prop()


@pytest.mark.parametrize("name", settable(controller_defaults, ("control_period", "robot_description_file")))
def test_controller_parameter(controller, name):
    default = controller_defaults()[name]

    def internal():
        law = controller.run.law
        return (law.name, id(law), controller.run.switcher.blend_time, controller.run.decimation,
                controller.run.max_effort)

    @SETTINGS
    @given(st.one_of(anything, st.just(default)))
    def prop(value):
        check_set(controller, name, value, lambda n, v, cur: controller_allows(n, v), internal)
    prop()


@pytest.mark.parametrize("name", list(trajectory_defaults()))
def test_trajectory_parameter_is_read_only(trajectory, name):
    @settings(max_examples=max(20, EXAMPLES // 4), deadline=None, derandomize=True)
    @given(anything)
    def prop(value):
        check_set(trajectory, name, value, lambda n, v, cur: False, lambda: trajectory.next_k)
    prop()


# ----- /joint_commands --------------------------------------------------------------------------
names_st = st.one_of(st.just(JOINTS), st.permutations(JOINTS), st.lists(st.sampled_from(JOINTS + ["elbow", ""]),
                                                                          max_size=4))
efforts_st = st.one_of(st.lists(st.floats(-100, 100), min_size=3, max_size=3), st.lists(floats, max_size=4))


@SETTINGS
@given(st.data())
def test_joint_commands_fields(fresh_plant, data):
    plant = fresh_plant
    plant.run.set_duration(0.0)
    plant.loop.started = True
    run, q, qd, k = plant.run, plant.plant.q.copy(), plant.plant.qd.copy(), plant.plant.k
    current = plant.plant.time_ns
    names = data.draw(names_st)
    effort = data.draw(efforts_st)
    stamp = data.draw(st.one_of(st.just(current), st.just(current - 1_000_000), st.integers(0, 2**62)))
    source = data.draw(st.sampled_from(["", "/controller#1"]))
    msg = JointState(name=names, effort=effort, position=data.draw(st.lists(floats, max_size=4)))
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 1_000_000_000) if stamp < 2**31 * 10**9 else (0, 0)
    msg.header.frame_id = source
    raw = serialize_message(msg)
    if data.draw(st.booleans()) and len(raw) > 4:   # sometimes a corrupted payload
        cut = data.draw(st.integers(0, len(raw) - 1))
        raw = raw[:cut] + data.draw(st.binary(max_size=8))
    counts = dict(run.counts)
    plant.on_command(raw)
    stepped = plant.plant.k == k + 1
    if not stepped:
        assert plant.plant.k == k and np.array_equal(plant.plant.q, q) and np.array_equal(plant.plant.qd, qd)
        assert sum(run.counts.values()) == sum(counts.values()) + 1   # every non-step is counted once
    else:
        arr = np.asarray(effort, float)
        assert sorted(names) == sorted(JOINTS) and len(names) == 3 and arr.size == 3 and np.all(np.isfinite(arr))
        assert run.answered_ns == current


@pytest.mark.parametrize("class_path, name, value", [
    ("ftc_ros.nodes.plant_node:PlantNode", "uncertainty.coulomb", [1.0, 2.0]),
    ("ftc_ros.nodes.controller_node:ControllerNode", "control_law", "no_such_law"),
    ("ftc_ros.nodes.trajectory_node:TrajectoryNode", "trajectory.amplitude", [1.0, 2.0]),
])
def test_a_refused_start_up_destroys_the_node_it_made(ros, class_path, name, value):
    """A constructor that refuses its parameters takes its rcl node with it (a participant's entity left
    to the interpreter's exit can hang it there): the graph of the context no longer has the node."""
    import importlib
    module, cls_name = class_path.split(":")
    cls = getattr(importlib.import_module(module), cls_name)
    probe = rclpy.create_node("probe", context=ros)
    own = cls_name.lower().removesuffix("node")

    def count() -> int:   # the module's other tests may hold a node of that name in this context
        return [n for n, _ in probe.get_node_names_and_namespaces()].count(own)
    try:
        before = count()
        with pytest.raises(ValueError):
            cls(context=ros, parameter_overrides=[Parameter(name, value=value)])
        assert count() == before
    finally:
        probe.destroy_node()

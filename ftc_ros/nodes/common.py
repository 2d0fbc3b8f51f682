"""What the nodes share: parameter declaration from the packaged defaults, message helpers, main()."""

from __future__ import annotations

import functools
import gc
import importlib
import os
import re
import sys
import time
from collections.abc import Callable, Iterable
from typing import Any, NamedTuple

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from ..params.events import Schedule, parse_events
from ..params.schema import ROS_BUILTIN, check_type, known_parameters, unknown_message
from ..run.signals import die_with_parent, stop_on_signals
from ..wire.timebase import ns_to_seconds, ns_to_stamp, stamp_ns

#: State, command and signal topics: reliable, with a queue deep enough that a recorder which
#: pauses to write a chunk loses nothing.
STATE_QOS = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: What the controller takes from /joint_states and the plant from /joint_commands: only the newest
#: sample matters (lockstep has one outstanding; in realtime an old one is worthless), so a
#: controller that falls behind answers the latest state instead of working through a backlog.
LATEST_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: What the plant takes from /joint_commands: a short queue, drained in full, so that one sender's
#: flood cannot displace another sender's answer; the run's stamp rules discard what is old.
COMMAND_QOS = QoSProfile(depth=64, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: /reference: late joiners (a restarted controller) get the latest windows; 16 windows (1.6 s of
#: reference at the defaults) are more than a lockstep plant may run ahead of the recorder.
REFERENCE_QOS = QoSProfile(depth=16, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: /recorder/progress: every acknowledgement counts until a newer one arrives.
PROGRESS_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: /clock as simulators publish it.
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST)


def as_declared(param: Parameter, declared: Parameter.Type) -> Parameter:
    """An integer (array) given for a double (array) parameter, as that double: ``fault.onset 6``
    means 6.0, as users of ``ros2 param set`` and ``-p name:=6`` expect. Anything else unchanged."""
    t = Parameter.Type
    if declared == t.DOUBLE and param.type_ == t.INTEGER:
        return Parameter(param.name, t.DOUBLE, float(param.value))
    if declared == t.DOUBLE_ARRAY and param.type_ == t.INTEGER_ARRAY:
        return Parameter(param.name, t.DOUBLE_ARRAY, [float(v) for v in param.value])
    return param


def declare_all(node: Node, defaults: dict[str, Any], read_only: Iterable[str] = (),
                docs: dict[str, str] | None = None) -> None:
    """Declare each parameter with its default (its type follows the default's); integers given
    for doubles, on the command line or later, are taken as doubles (:func:`as_declared`)."""
    read_only, docs = set(read_only), docs or {}
    overrides = getattr(node, "_parameter_overrides", {})   # -p NAME:=VALUE and --params-file values
    check_overrides(node, defaults, overrides)
    for name, value in defaults.items():
        declared = Parameter.Type.from_parameter_value(value)
        if name in overrides:
            overrides[name] = as_declared(overrides[name], declared)
        desc = ParameterDescriptor(description=docs.get(name, ""), read_only=name in read_only)
        node.declare_parameter(name, value, desc)

    def coerce(params: list[Parameter]) -> list[Parameter]:
        return [as_declared(p, node.get_parameter(p.name).type_) if node.has_parameter(p.name) else p
                for p in params]
    node.add_pre_set_parameters_callback(coerce)


def command_line_params(argv: list[str]) -> dict[str, Any]:
    """``-p NAME:=VALUE`` (or ``--param``) items after ``--ros-args``, values read as YAML, as rcl does."""
    import yaml
    out, ros = {}, False
    for i, arg in enumerate(argv):
        if arg == "--ros-args":
            ros = True
        elif ros and arg in ("-p", "--param") and i + 1 < len(argv):
            name, _, raw = argv[i + 1].partition(":=")
            try:
                out[name.strip()] = yaml.safe_load(raw)
            except yaml.YAMLError:
                out[name.strip()] = raw
    return out


def check_overrides(node: Node, defaults: dict[str, Any], overrides: dict[str, Parameter]) -> None:
    """Refuse at start (ValueError: one line, exit 2): a ``-p`` name no ftc_ros node declares (a typo:
    with the closest valid names), and a value of the wrong type for one of this node's parameters
    (``fault.onset:=abc``, ``fault.enabled:=2``). A parameter file's names for other nodes (``/**``)
    are theirs, not refused here."""
    known = known_parameters() | set(defaults) | set(ROS_BUILTIN)
    given = command_line_params(sys.argv)
    for name, value in given.items():
        if name not in known:
            raise ValueError(unknown_message(name, known, f"/{node.get_name()} or any ftc_ros node"))
        if name in defaults:   # checked as given: a parameter file's value for it may take its place
            check_type(name, value, defaults[name])
    for name, param in overrides.items():
        if name in defaults:
            check_type(name, param.value, defaults[name])


def current_params(node: Node, names: Iterable[str]) -> dict[str, Any]:
    """``{name: value}`` of declared parameters."""
    return {n: node.get_parameter(n).value for n in names}


def merged_with(node: Node, names: Iterable[str], changes: list[Parameter]) -> dict[str, Any]:
    """Current values overlaid with a pending change set (what the node would hold if accepted)."""
    flat = current_params(node, names)
    for p in changes:
        flat[p.name] = list(p.value) if isinstance(p.value, (list, tuple, np.ndarray)) else p.value
    return flat


def handle_parameter_changes(node: Node, names: Iterable[str], check: Callable[[dict[str, Any], set[str]], Any],
                             apply: Callable[[dict[str, Any], set[str], Any], None]) -> None:
    """Every node's one handler of ``ros2 param set``: the change set merged over the node's current values
    (``names``), checked as a whole by ``check(flat, changed)``, whose ``ValueError`` refuses it (the node
    untouched, the reason returned to the caller), then ``apply(flat, changed, checked)`` with what the check
    returned."""
    names = list(names)

    def on_set_parameters(params: list[Parameter]) -> SetParametersResult:
        changed = {p.name for p in params}
        flat = merged_with(node, names, params)
        try:
            checked = check(flat, changed)
        except ValueError as exc:
            return refuse(str(exc))
        apply(flat, changed, checked)
        return accept()
    node.add_on_set_parameters_callback(on_set_parameters)


def accept() -> SetParametersResult:
    """An accepted parameter change (SetParametersResult successful)."""
    return SetParametersResult(successful=True)


def refuse(reason: str) -> SetParametersResult:
    """A refused parameter change with its reason (logged and returned to the caller, as ``ros2 param set`` shows
    it)."""
    return SetParametersResult(successful=False, reason=reason)


def publishers_of(node: Node, topic: str) -> list[str]:
    """The nodes publishing ``topic``, sorted (one entry per publisher: two graphs' /controller appear twice)."""
    return sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in node.get_publishers_info_by_topic(topic))


def to_stamp(ns: int) -> Time:
    """Integer nanoseconds -> builtin_interfaces/Time."""
    sec, nanosec = ns_to_stamp(ns)
    return Time(sec=sec, nanosec=nanosec)


from_stamp = stamp_ns   # builtin_interfaces/Time -> ns (the core's one decoder of stamps)


def node_main(node_name: str, doc: str, defaults: Callable[[], dict], factory: Callable[[], Node],
              argv: list[str] | None = None, executor_factory=None, docs: dict[str, str] | None = None) -> int:
    """``main()`` of every node: ``--help`` lists the parameters; otherwise :func:`run_node`."""
    argv = sys.argv if argv is None else argv
    if "--help" in argv[1:2] or "-h" in argv[1:2]:
        print_help(node_name, doc.splitlines()[0], defaults(), docs or {})
        return 0
    return run_node(factory, argv, executor_factory, node_name)


def print_help(node_name: str, summary: str, defaults: dict[str, Any], docs: dict[str, str]) -> None:
    """``<node> --help``: every parameter with its meaning, unit, what is allowed, read-only and default."""
    summary = summary.split(":", 1)[1].strip() if summary.startswith(node_name + ":") else summary
    summary = re.sub(r":(?:mod|class|func|meth|data|attr):`~?([^`]+)`", r"\1", summary).replace("``", "")
    print(f"{node_name}: {summary}\n\nusage: ros2 run ftc_ros {node_name} [--ros-args "
          "-p NAME:=VALUE --params-file FILE ...]\n\nparameters (defaults from config/paper.yaml):")
    for name, value in defaults.items():
        print(f"  {name} = {value!r}")
        if docs.get(name):
            print(f"      {docs[name]}")


def make_executor():
    """rclpy's EventsExecutor (measured 1.35x the lockstep rate of SingleThreadedExecutor here,
    docs/performance-notes.md); ``FTC_ROS_EXECUTOR=single`` selects SingleThreadedExecutor."""
    if os.environ.get("FTC_ROS_EXECUTOR", "events") == "single":
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def _threads() -> list[int]:
    """The ids of this process's threads (the middleware's included)."""
    return [int(tid) for tid in os.listdir("/proc/self/task")]


def set_thread_priority(node: Node, priority: int) -> None:
    """SCHED_FIFO at ``priority`` for every thread of this process (the middleware's receive
    threads deliver the messages), as ros2_control's controller manager does (``thread_priority``,
    50 by default); 0 = normal scheduling. Without the permission it says so once and runs on
    (Linux keeps 5 % of each second for other tasks: sched_rt_runtime_us)."""
    if priority <= 0:
        return
    try:
        for tid in _threads():
            os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError, AttributeError) as exc:
        node.get_logger().warning(f"could not enable SCHED_FIFO at priority {priority} ({exc}); running with "
                                  "normal scheduling: realtime deadlines may be missed on a busy machine")


def set_cpu_affinity(node: Node, cpus: Iterable[int]) -> None:
    """Every thread of this process (and the threads it starts later, which inherit it) on ``cpus``
    (``cpu_affinity``; [-1]: left to the operating system), as ros2_control's controller manager
    pins its loop. A CPU this process may not use is said once and the node runs unpinned."""
    cpus = [int(c) for c in cpus]
    if cpus == [-1]:
        return
    allowed = os.sched_getaffinity(0)
    if not set(cpus) <= allowed:
        node.get_logger().warning(f"cpu_affinity {cpus}: this process may only use CPUs {sorted(allowed)}; "
                                  "running unpinned")
        return
    try:
        for tid in _threads():
            os.sched_setaffinity(tid, cpus)
    except OSError as exc:
        node.get_logger().warning(f"could not pin to CPUs {cpus} ({exc}); running unpinned")


def run_node(factory: Callable[[], Node], argv: list[str] | None = None, executor_factory=None,
             node_name: str = "node") -> int:
    """Standard main: init, spin until the node says it is done or a signal, shut down cleanly.

    A configuration that cannot start (a refused parameter, a missing file, a malformed
    ``--params-file``) is one line on stderr naming what is wrong, and exit code 2.
    """
    die_with_parent()   # started by an ftc_ros command: not one second longer than it
    try:
        rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # noqa: BLE001 - rcl's parser errors have no common Python type
        print(f"{node_name}: error: cannot start: {str(exc).strip()}", file=sys.stderr)
        return 2
    stopping, _ = stop_on_signals()   # a lock-free flag: rclpy's own handler would shut the context down
                                     # under a running callback
    node, code = None, 0
    try:
        try:
            node = factory()
        except (ValueError, OSError, ParameterException) as exc:   # OSError: an output it cannot write, say
            print(f"{node_name}: error: {exc}", file=sys.stderr)
            return 2
        if node.has_parameter("cpu_affinity"):   # every node that declares it, before the executor's threads
            set_cpu_affinity(node, node.get_parameter("cpu_affinity").value)
        gc.freeze()   # start-up objects leave the collector's view: shorter pauses in the 1 kHz loop
        executor = (executor_factory or make_executor)()
        executor.add_node(node)
        poll = getattr(node, "poll", None)   # a node with its own deadline (the realtime plant)
        while not stopping.stopped and rclpy.ok() and not getattr(node, "done", False):
            executor.spin_once(timeout_sec=poll() if poll else 0.1)
        code = int(getattr(node, "exit_code", 0))
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close:
                close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code


def destroyed_if_refused(init: Callable) -> Callable:
    """For a node's ``__init__``: a constructor that raises (a refused parameter, say) destroys the
    rcl node it has already made before the error goes on, rather than leaving the middleware's
    participant to the interpreter's exit, where its destruction races rclpy's own teardown."""
    @functools.wraps(init)
    def wrapper(self: Node, *args, **kwargs) -> None:
        try:
            init(self, *args, **kwargs)
        except BaseException:
            try:
                _ = self.handle   # raises while Node.__init__ itself did not finish: nothing to destroy
            except AttributeError:
                raise
            self.destroy_node()
            raise
    return wrapper


def tf_on_graph() -> bool:
    """Whether tf2_msgs is installed (a ROS install has it; here the set-up builds it: interfaces/):
    then the plant publishes /tf and /tf_static, and the recorder and the live view take them from the
    graph; without it they derive them from /joint_states and the URDF."""
    try:
        import tf2_msgs.msg  # noqa: F401
    except ImportError:
        return False
    return True


class RunEndWatch:
    """Says once in ``node``'s log when the plant's run is done (its ``plant: run`` status on
    /fault_status turns ``done``), and again for each later run: the node stays up for the next plant."""

    def __init__(self, node: Node):
        from diagnostic_msgs.msg import DiagnosticArray
        self.node, self.ended = node, False
        self.sub = node.create_subscription(DiagnosticArray, "/fault_status", self.on_status, 10)

    def on_status(self, msg) -> None:
        for status in msg.status:
            if status.name != "plant: run":
                continue
            values = {kv.key: kv.value for kv in status.values}
            state = values.get("state")
            if state == "done" and not self.ended:
                self.ended = True
                self.node.get_logger().info(f"the plant's run is done (t = {values.get('time', '?')} s); staying up "
                                            "for the next run (Ctrl-C stops this node)")
            elif state in ("waiting", "running"):
                self.ended = False


def get_message(type_name: str):
    """``pkg/msg/Type`` -> the generated Python class."""
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


class EventPlayer:
    """A node's share of the scheduled changes (its ``events`` parameter, :mod:`ftc_ros.params.events`),
    applied through the node's own parameter services when sim time reaches them: checked by its
    rules, recorded on /parameter_events, exactly as ``ros2 param set`` would."""

    def __init__(self, node: Node, texts: Iterable[str]):
        self.node = node
        self.schedule = Schedule(parse_events([t for t in texts if t]), f"/{node.get_name()}")

    def play(self, time_ns: int) -> None:
        """Apply every event due at the period starting at ``time_ns``."""
        if time_ns < self.schedule.next_ns:   # nothing due: one comparison in the 1 kHz loop
            return
        for e in self.schedule.due(time_ns):
            result = self.node.set_parameters([Parameter(e.name, value=e.value)])[0]
            log = self.node.get_logger()
            if result.successful:
                log.info(f"event at t={ns_to_seconds(time_ns):g} s: {e.name} = {e.value!r}")
            else:
                log.error(f"event at t={ns_to_seconds(time_ns):g} s: {e.name} = {e.value!r} refused: {result.reason}")


class Received(NamedTuple):
    """One message taken from an :class:`Inbox`: when it arrived and was sent (ns), where, and its CDR."""

    received_ns: int
    topic: str
    type_name: str
    data: bytes
    sent_ns: int


class Inbox:
    """Raw subscriptions on a node no executor waits on (the recorder's and the live view's): nothing
    wakes per message; :meth:`take` drains every queue in one batch, in the order received. Latched
    topics (``latched``) subscribe transient local, the others reliable with ``depth`` each."""

    def __init__(self, owner: Node, name: str, topics: dict[str, str], depth: int, latched: Iterable[str] = (),
                 latched_depth: int = 10):
        latched_qos = QoSProfile(depth=latched_depth, reliability=ReliabilityPolicy.RELIABLE,
                                 history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        queue = QoSProfile(depth=int(depth), reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
        self.node = Node(name, context=owner.context)
        latched = set(latched)
        self.subs = [(topic, type_name, self.node.create_subscription(
            get_message(type_name), topic, lambda _m: None, latched_qos if topic in latched else queue, raw=True))
            for topic, type_name in topics.items()]

    def take(self) -> list[Received]:
        """Every message waiting, sorted by receive time."""
        batch = []
        for topic, type_name, sub in self.subs:
            while (taken := sub.handle.take_message(sub.msg_type, True)) is not None:
                data, info = taken
                now = time.time_ns()
                batch.append(Received(info.get("received_timestamp") or now, topic, type_name, data,
                                      info.get("source_timestamp") or now))
        batch.sort(key=lambda m: m.received_ns)
        return batch

    def destroy(self) -> None:
        self.node.destroy_node()

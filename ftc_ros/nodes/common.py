"""What the nodes share: parameter declaration from the packaged defaults, message helpers, main()."""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..scenario import load_params_file
from ..timebase import ns_to_stamp, stamp_to_ns

#: State, command and signal topics: reliable, with a queue deep enough that a recorder which
#: pauses to write a chunk loses nothing.
STATE_QOS = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: What the controller takes from /joint_states and the plant from /joint_commands: only the newest
#: sample matters (lockstep has one outstanding; in realtime an old one is worthless), so a
#: controller that falls behind answers the latest state instead of working through a backlog.
LATEST_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
#: /reference: late joiners (a restarted controller) get the latest windows.
REFERENCE_QOS = QoSProfile(depth=4, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: /clock as simulators publish it.
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST)


def packaged_defaults(prefixes: Iterable[str] = (), names: Iterable[str] = ()) -> dict[str, Any]:
    """Defaults from the packaged config/paper.yaml: keys under ``prefixes`` plus ``names``."""
    flat = load_params_file()
    prefixes, names = tuple(prefixes), set(names)
    return {k: v for k, v in flat.items() if k in names or any(k.startswith(p + ".") for p in prefixes)}


def declare_all(node: Node, defaults: dict[str, Any], read_only: Iterable[str] = (),
                docs: dict[str, str] | None = None) -> None:
    """Declare each parameter with its default (its type follows the default's)."""
    read_only, docs = set(read_only), docs or {}
    for name, value in defaults.items():
        desc = ParameterDescriptor(description=docs.get(name, ""), read_only=name in read_only)
        node.declare_parameter(name, value, desc)


def current_params(node: Node, names: Iterable[str]) -> dict[str, Any]:
    """``{name: value}`` of declared parameters."""
    return {n: node.get_parameter(n).value for n in names}


def merged_with(node: Node, names: Iterable[str], changes: list[Parameter]) -> dict[str, Any]:
    """Current values overlaid with a pending change set (what the node would hold if accepted)."""
    flat = current_params(node, names)
    for p in changes:
        flat[p.name] = list(p.value) if isinstance(p.value, (list, tuple, np.ndarray)) else p.value
    return flat


def accept() -> SetParametersResult:
    return SetParametersResult(successful=True)


def refuse(reason: str) -> SetParametersResult:
    return SetParametersResult(successful=False, reason=reason)


def to_stamp(ns: int) -> Time:
    sec, nanosec = ns_to_stamp(ns)
    return Time(sec=sec, nanosec=nanosec)


def from_stamp(stamp: Time) -> int:
    return stamp_to_ns(stamp.sec, stamp.nanosec)


def order_by_name(names: list[str], values, expected: list[str]) -> np.ndarray | None:
    """``values`` (paired with ``names``) reordered to ``expected``; None if names differ."""
    if len(names) != len(expected) or len(values) != len(expected) or set(names) != set(expected):
        return None
    if list(names) == expected:
        return np.asarray(values, dtype=float)
    index = {n: i for i, n in enumerate(names)}
    return np.asarray([values[index[n]] for n in expected], dtype=float)


def node_main(node_name: str, doc: str, defaults: Callable[[], dict], factory: Callable[[], Node],
              argv: list[str] | None = None, executor_factory=None) -> int:
    """``main()`` of every node: ``--help`` lists the parameters; otherwise :func:`run_node`."""
    argv = sys.argv if argv is None else argv
    if "--help" in argv[1:2] or "-h" in argv[1:2]:
        print_help(node_name, doc.splitlines()[0], defaults())
        return 0
    return run_node(factory, argv, executor_factory)


def print_help(node_name: str, summary: str, defaults: dict[str, Any]) -> None:
    print(f"{node_name}: {summary}\n\nusage: ros2 run ftc_ros {node_name} [--ros-args -p NAME:=VALUE "
          "--params-file FILE ...]\n\nparameters (defaults from config/paper.yaml):")
    for name, value in defaults.items():
        print(f"  {name} = {value!r}")


def make_executor():
    """rclpy's EventsExecutor (measured 1.35x the lockstep rate of SingleThreadedExecutor here,
    docs/performance.md); ``FTC_ROS_EXECUTOR=single`` selects SingleThreadedExecutor."""
    if os.environ.get("FTC_ROS_EXECUTOR", "events") == "single":
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def run_node(factory: Callable[[], Node], argv: list[str] | None = None, executor_factory=None) -> int:
    """Standard main: init, spin until the node says it is done or Ctrl-C, shut down cleanly."""
    rclpy.init(args=argv)
    node = None
    code = 0
    try:
        node = factory()
        gc.freeze()   # start-up objects leave the collector's view: shorter pauses in the 1 kHz loop
        executor = (executor_factory or make_executor)()
        executor.add_node(node)
        poll = getattr(node, "poll", None)   # a node with its own deadline (the realtime plant)
        while rclpy.ok() and not getattr(node, "done", False):
            executor.spin_once(timeout_sec=poll() if poll else 0.1)
        code = int(getattr(node, "exit_code", 0))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if node is not None and rclpy.ok():
            raise
        # a callback that ran into the shutdown a signal started (its handles are gone): a clean stop
    except (ValueError, FileNotFoundError) as exc:  # bad configuration at start-up
        print(f"[{sys.argv[0]}] error: {exc}", file=sys.stderr)
        code = 2
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close:
                close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code

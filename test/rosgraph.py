"""Test helper: an isolated ROS 2 graph of real node processes, and an observer node in this process.

Every Graph gets its own ROS_DOMAIN_ID (discovery on localhost only), so tests that run at
the same time never hear each other.
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from collections import defaultdict
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

from ftc_ros.cli.procs import graph_env, start_node, stop
from ftc_ros.nodes.common import REFERENCE_QOS

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
_DOMAINS = itertools.count((os.getpid() * 7) % 60 + 1)
OBSERVE_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_ALL)


class Graph:
    """Start nodes with ``start``; watch topics with ``watch``; stop everything on exit."""

    def __init__(self, tmp: Path):
        self.domain = next(_DOMAINS) % 100 + 1
        self.env = graph_env(self.domain)
        self.tmp = tmp
        self.procs: dict[str, object] = {}
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=self.domain)
        self.node = rclpy.create_node("test_observer", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.messages: dict[str, list] = defaultdict(list)
        self.lock = threading.Lock()
        self._stop = False
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        while not self._stop and self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - shutdown races
                if self._stop:
                    return
                raise

    def start(self, name: str, *args: str):
        log = self.tmp / f"{name}-{len([k for k in self.procs if k.startswith(name)])}.log"
        proc = start_node(name, list(args), self.env, log)
        self.procs[f"{name}#{proc.pid}"] = proc
        proc.log_path = log
        return proc

    def watch(self, topic: str, msg_type, arrivals: list | None = None) -> list:
        """Collect messages of ``topic``; with ``arrivals``, also their arrival times (monotonic s)."""
        box = self.messages[topic]

        def on_message(msg):
            box.append(msg)
            if arrivals is not None:
                arrivals.append(time.monotonic())
        qos = REFERENCE_QOS if topic == "/reference" else OBSERVE_QOS   # late joiners get the latest windows
        with self.lock:
            self.node.create_subscription(msg_type, topic, on_message, qos)
        return box

    def publisher(self, topic: str, msg_type):
        with self.lock:
            return self.node.create_publisher(msg_type, topic, OBSERVE_QOS)

    def wait_for(self, predicate, timeout: float = 30.0, what: str = "condition") -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return
            time.sleep(0.02)
        raise AssertionError(f"timed out after {timeout} s waiting for {what}\n{self.logs()}")

    def set_params(self, node_name: str, **values) -> list:
        """Set parameters one by one (as ``ros2 param set`` does); returns the SetParametersResults."""
        client = AsyncParameterClient(self.node, node_name)
        assert client.wait_for_services(timeout_sec=20), f"{node_name} parameter services not found"
        results = []
        for name, value in values.items():
            fut = client.set_parameters([Parameter(name.replace("__", "."), value=value)])
            deadline = time.monotonic() + 10
            while not fut.done() and time.monotonic() < deadline:
                time.sleep(0.005)
            assert fut.done(), f"no answer from {node_name} setting {name}"
            results.append(fut.result().results[0])
        return results

    def get_param(self, node_name: str, name: str):
        client = AsyncParameterClient(self.node, node_name)
        assert client.wait_for_services(timeout_sec=20)
        fut = client.get_parameters([name])
        while not fut.done():
            time.sleep(0.005)
        return parameter_value_to_python(fut.result().values[0])

    def logs(self) -> str:
        out = []
        for key, p in self.procs.items():
            text = Path(p.log_path).read_text() if Path(p.log_path).exists() else ""
            out.append(f"--- {key} (rc={p.poll()}) ---\n{text[-3000:]}")
        return "\n".join(out)

    def close(self):
        stop(list(self.procs.values()))
        self._stop = True
        self.thread.join(timeout=2)
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

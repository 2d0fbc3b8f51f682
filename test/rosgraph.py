"""Test helper: an isolated ROS 2 graph of real node processes, and an observer node in this process.

Every Graph reserves its own ROS_DOMAIN_ID through the project's graph runner
(:class:`ftc_ros.cli.graph.DomainLease`: domain_coordinator's port and a lock file per domain, so
tests, experiments and other packages' ROS tests that run at the same time never share one;
discovery on localhost only). Waits are on conditions with
deadlines, and a node that dies while a test waits fails it with the node's log.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections import defaultdict, deque
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

from ftc_ros.cli.graph import DomainLease, GraphRunner
from ftc_ros.nodes.common import REFERENCE_QOS

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
#: Deadlines of waits are stretched by this factor (FTC_TEST_PATIENCE, default 4): a machine 3x slower
#: and busy with other work still meets them; only a condition that never comes fails.
PATIENCE = float(os.environ.get("FTC_TEST_PATIENCE", "4"))
OBSERVE_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_ALL)
#: A view of the newest message only: its one-deep queue never holds a backlog (KEEP_ALL views lag under load).
NEWEST_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)


class Graph:
    """Start nodes with ``start``; watch topics with ``watch``; stop everything on exit."""

    def __init__(self, tmp: Path):
        self.runner = GraphRunner(tmp, DomainLease.reserve(), label="test graph")   # never the environment's
        self.domain = self.runner.domain
        self.tmp = tmp
        self.procs = self.runner.procs   # role -> process; roles are "<node>#<n>"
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

    @property
    def env(self) -> dict[str, str]:
        """The graph's environment (its domain, discovery on localhost); a test may extend it."""
        return self.runner.env

    @env.setter
    def env(self, value: dict[str, str]) -> None:
        self.runner.env = value

    def _spin(self):
        while not self._stop and self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - shutdown races
                if self._stop:
                    return
                raise

    def start(self, name: str, *args: str):
        n = len([k for k in self.procs if k.startswith(name + "#")])
        proc = self.runner.start(f"{name}#{n}", name, list(args), self.tmp / f"{name}-{n}.log")
        proc.log_path = self.runner.logs[f"{name}#{n}"]
        return proc

    def start_loop(self, law: str | None = "ftsmc", plant: tuple[str, ...] = (), controller: tuple[str, ...] = (),
                   trajectory: tuple[str, ...] = (), observers: int = 0, duration: float = 0.0):
        """The one start sequence of the tests: trajectory and controller (sim time; ``law`` None: the
        node's default), then the plant waiting for the controller (or the link that relays for it) and
        ``observers`` subscriptions more (``watch`` them first); returns (controller, plant)."""
        sim = ("-p", "use_sim_time:=true")
        self.start("trajectory_node", *sim, *trajectory)
        ctrl = self.start("controller_node", *sim, *(("-p", f"control_law:={law}") if law else ()), *controller)
        plant_proc = self.start("plant_node", "-p", f"duration:={duration}", "-p",
                                f"wait_for_subscribers:={1 + observers}", *plant)
        return ctrl, plant_proc

    def watch(self, topic: str, msg_type, arrivals: list | None = None) -> list:
        """Collect messages of ``topic``; with ``arrivals``, also their arrival times (monotonic s)."""
        box = self.messages[topic]

        def on_message(msg):
            box.append(msg)
            if arrivals is not None:
                arrivals.append(time.monotonic())
        qos = REFERENCE_QOS if topic in ("/reference", "/tf_static") else OBSERVE_QOS   # late joiners: the latest
        with self.lock:
            self.node.create_subscription(msg_type, topic, on_message, qos)
        return box

    def watch_newest(self, topic: str, msg_type) -> deque:
        """The newest message of ``topic`` as ``box[-1]`` (empty until one came): a measure of pace that a
        backlog of this test's KEEP_ALL views does not delay by more than one turn of its executor."""
        box = deque(maxlen=1)
        with self.lock:
            self.node.create_subscription(msg_type, topic, lambda msg: box.append(msg), NEWEST_QOS)
        return box

    def publisher(self, topic: str, msg_type):
        with self.lock:
            return self.node.create_publisher(msg_type, topic, OBSERVE_QOS)

    def drop_publisher(self, publisher) -> None:
        """The test's publisher leaves the graph."""
        with self.lock:
            self.node.destroy_publisher(publisher)

    def wait_for(self, predicate, timeout: float = 60.0, what: str = "condition") -> None:
        """Until ``predicate()``, within ``timeout`` times :data:`PATIENCE` (a condition with a deadline
        generous for a busy machine, never a measure of speed)."""
        deadline = time.monotonic() + timeout * PATIENCE
        while time.monotonic() < deadline:
            if predicate():
                return
            time.sleep(0.02)
        raise AssertionError(f"timed out after {timeout * PATIENCE:g} s waiting for {what}\n{self.logs()}")

    def _answer(self, fut, what: str, timeout: float = 30.0):
        deadline = time.monotonic() + timeout
        while not fut.done() and time.monotonic() < deadline:
            time.sleep(0.005)
        assert fut.done(), f"no answer within {timeout:g} s: {what}"
        return fut.result()

    def set_params(self, node_name: str, **values) -> list:
        """Set parameters one by one (as ``ros2 param set`` does); returns the SetParametersResults."""
        client = AsyncParameterClient(self.node, node_name)
        assert client.wait_for_services(timeout_sec=60), f"{node_name} parameter services not found"
        results = []
        for name, value in values.items():
            fut = client.set_parameters([Parameter(name.replace("__", "."), value=value)])
            results.append(self._answer(fut, f"{node_name} setting {name}").results[0])
        return results

    def get_param(self, node_name: str, name: str):
        client = AsyncParameterClient(self.node, node_name)
        assert client.wait_for_services(timeout_sec=60), f"{node_name} parameter services not found"
        fut = client.get_parameters([name])
        return parameter_value_to_python(self._answer(fut, f"{node_name} getting {name}").values[0])

    def logs(self) -> str:
        out = []
        for key, p in self.procs.items():
            text = Path(p.log_path).read_text() if Path(p.log_path).exists() else ""
            out.append(f"--- {key} (rc={p.poll()}) ---\n{text[-3000:]}")
        return "\n".join(out)

    def close(self):
        self.runner.close()   # every process stopped, the domain released
        self._stop = True
        self.thread.join(timeout=2)
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


def from_a_terminal() -> None:
    """A ``preexec_fn``: the command starts with SIGINT and SIGHUP at their defaults, as from a terminal,
    for the tests that press Ctrl-C on it or close its terminal. A suite started as a background job
    (``./scripts/test &``) or under ``nohup`` has them ignored, and a command started with a signal
    ignored rightly keeps ignoring it."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGHUP, signal.SIG_DFL)


MARKER = "FTC_TEST_MARKER"


def marked_env(env: dict | None = None) -> tuple[dict, str]:
    """An environment (``env``, else this process's) with a fresh marker that every process of a command
    inherits (its nodes, a pool's forked workers), and the marker, for :func:`marked_processes`."""
    marker = f"ftc-test-{os.getpid()}-{time.time_ns()}"
    return {**(os.environ if env is None else env), MARKER: marker}, marker


def marked_processes(marker: str, cmdline: str = "") -> list[int]:
    """The pids of this machine's processes carrying ``marker`` in their environment (and ``cmdline``
    in their command line)."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            if marker.encode() in Path(f"/proc/{pid}/environ").read_bytes() and \
                    cmdline.encode() in Path(f"/proc/{pid}/cmdline").read_bytes():
                found.append(int(pid))
        except OSError:   # gone meanwhile, or not ours to read
            continue
    return found


def left_behind(marker: str, timeout: float = 30.0) -> list[int]:
    """The processes still carrying ``marker`` once none is left or ``timeout`` times :data:`PATIENCE`
    has passed (a condition with a deadline: a process that is exiting takes its moment)."""
    deadline = time.monotonic() + timeout * PATIENCE
    while (left := marked_processes(marker)) and time.monotonic() < deadline:
        time.sleep(0.1)
    return left

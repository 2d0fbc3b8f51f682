"""A bare rclpy echo between two processes: the DDS round-trip baseline for the benchmarks.

``python -m ftc_ros.nodes.echo server [raw]`` answers every JointState on /bench/ping with the same
message on /bench/pong; ``client N [raw]`` sends N pings one after another and prints round trips/s.
Plain (the baseline of ``ftc-ros bench ros``): rclpy's default SingleThreadedExecutor and message
objects. ``raw``: the way the nodes themselves move messages (rclpy's EventsExecutor, the CDR bytes
published and taken as they are), the floor of a lockstep step's two DDS hops.

``sink`` takes every /bench/ping and does nothing; ``publish-cost R sleep|busy [N]`` publishes N (2,000) raw
JointStates, one per millisecond, to R sinks and prints the median CPU and wall microseconds of one
``publish`` call: between calls it sleeps (as a lockstep node waits on its peer) or stays busy (a
CPU that does not halt), which on a virtual machine is the difference between a cold and a warm call.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from .common import STATE_QOS


def executor(raw: bool):
    """The plain baseline's SingleThreadedExecutor, or the nodes' EventsExecutor."""
    if not raw:
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def serve(raw: bool = False) -> None:
    """Answer every /bench/ping with the same message on /bench/pong."""
    rclpy.init()
    node = Node("bench_echo_server")
    pub = node.create_publisher(JointState, "/bench/pong", STATE_QOS)
    node.create_subscription(JointState, "/bench/ping", pub.publish, STATE_QOS, raw=raw)
    _spin(node, raw)


def sink() -> None:
    """Take every /bench/ping (raw) and drop it: a reader for :func:`publish_cost`."""
    rclpy.init()
    node = Node("bench_sink")
    node.create_subscription(JointState, "/bench/ping", lambda _m: None, STATE_QOS, raw=True)
    _spin(node, True)


def _spin(node: Node, raw: bool) -> None:
    """Run ``node``'s callbacks until the process is told to stop."""
    ex = executor(raw)
    ex.add_node(node)
    try:
        while rclpy.ok():
            ex.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


def client(count: int, raw: bool = False) -> float:
    """Round trips per second over ``count`` sequential pings (after discovery)."""
    rclpy.init()
    node = Node("bench_echo_client")
    pub = node.create_publisher(JointState, "/bench/ping", STATE_QOS)
    got = []
    node.create_subscription(JointState, "/bench/pong", got.append, STATE_QOS, raw=raw)
    ex = executor(raw)
    ex.add_node(node)
    msg = JointState(name=["joint1", "joint2", "joint3"], position=[0.1, 0.2, 0.3], velocity=[0.0] * 3,
                     effort=[0.0] * 3)
    if raw:
        msg = serialize_message(msg)
    deadline = time.monotonic() + 20
    while not got and time.monotonic() < deadline:  # discovery
        pub.publish(msg)
        ex.spin_once(timeout_sec=0.05)
    got.clear()
    start = time.perf_counter()
    for _ in range(count):
        pub.publish(msg)
        while not got:
            ex.spin_once(timeout_sec=1.0)
        got.clear()
    rate = count / (time.perf_counter() - start)
    node.destroy_node()
    rclpy.shutdown()
    return rate


def publish_cost(readers: int, pacing: str, count: int = 2000) -> tuple[float, float]:
    """Median (CPU us, wall us) of one raw ``publish`` to ``readers`` matched sinks, a call per ms;
    between calls the thread sleeps (``sleep``) or spins (``busy``)."""
    rclpy.init()
    node = Node("bench_publisher")
    pub = node.create_publisher(JointState, "/bench/ping", STATE_QOS)
    msg = serialize_message(JointState(name=["joint1", "joint2", "joint3"], position=[0.1, 0.2, 0.3],
                                       velocity=[0.0] * 3, effort=[0.0] * 3))
    deadline = time.monotonic() + 30
    while pub.get_subscription_count() < readers and time.monotonic() < deadline:   # discovery
        time.sleep(0.05)
    if pub.get_subscription_count() < readers:
        raise SystemExit(f"only {pub.get_subscription_count()} of {readers} sinks matched in 30 s")
    time.sleep(0.5)
    cpu, wall = [], []
    for _ in range(count):
        t0, c0 = time.perf_counter(), time.thread_time()
        pub.publish(msg)
        c1, t1 = time.thread_time(), time.perf_counter()
        cpu.append(c1 - c0)
        wall.append(t1 - t0)
        if pacing == "busy":
            while time.perf_counter() < t0 + 1e-3:
                pass
        else:
            time.sleep(max(0.0, t0 + 1e-3 - time.perf_counter()))
    node.destroy_node()
    rclpy.shutdown()
    return 1e6 * sorted(cpu)[count // 2], 1e6 * sorted(wall)[count // 2]


if __name__ == "__main__":
    raw_path = sys.argv[-1] == "raw"
    if sys.argv[1] == "sink":
        sink()
    elif sys.argv[1] == "publish-cost":
        cpu_us, wall_us = publish_cost(int(sys.argv[2]), sys.argv[3], *(int(a) for a in sys.argv[4:5]))
        print(f"{cpu_us:.2f} {wall_us:.2f}")
    elif sys.argv[1] == "server":
        serve(raw_path)
    else:
        print(f"{client(int(sys.argv[2]), raw_path):.1f}")

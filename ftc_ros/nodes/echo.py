"""A bare rclpy echo between two processes: the DDS round-trip baseline for the benchmarks.

``python -m ftc_ros.nodes.echo server [raw]`` answers every JointState on /bench/ping with the same
message on /bench/pong; ``client N [raw]`` sends N pings one after another and prints round trips/s.
Plain (the baseline of ``ftc-ros bench ros``): rclpy's default SingleThreadedExecutor and message
objects. ``raw``: the way the nodes themselves move messages (rclpy's EventsExecutor, the CDR bytes
published and taken as they are), the floor of a lockstep step's two DDS hops.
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
    rclpy.init()
    node = Node("bench_echo_server")
    pub = node.create_publisher(JointState, "/bench/pong", STATE_QOS)
    node.create_subscription(JointState, "/bench/ping", pub.publish, STATE_QOS, raw=raw)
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


if __name__ == "__main__":
    raw_path = sys.argv[-1] == "raw"
    if sys.argv[1] == "server":
        serve(raw_path)
    else:
        print(f"{client(int(sys.argv[2]), raw_path):.1f}")

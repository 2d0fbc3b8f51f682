"""A bare rclpy echo between two processes: the DDS round-trip baseline for the benchmarks.

``python -m ftc_ros.nodes.echo server`` answers every JointState on /bench/ping with the same
message on /bench/pong; ``client N`` sends N pings one after another and prints round trips/s.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState

from .common import STATE_QOS


def serve() -> None:
    rclpy.init()
    node = Node("bench_echo_server")
    pub = node.create_publisher(JointState, "/bench/pong", STATE_QOS)
    node.create_subscription(JointState, "/bench/ping", pub.publish, STATE_QOS)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    try:
        while rclpy.ok():
            ex.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


def client(count: int) -> float:
    """Round trips per second over ``count`` sequential pings (after discovery)."""
    rclpy.init()
    node = Node("bench_echo_client")
    pub = node.create_publisher(JointState, "/bench/ping", STATE_QOS)
    got = []
    node.create_subscription(JointState, "/bench/pong", got.append, STATE_QOS)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    msg = JointState(name=["joint1", "joint2", "joint3"], position=[0.1, 0.2, 0.3], velocity=[0.0] * 3,
                     effort=[0.0] * 3)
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
    if sys.argv[1] == "server":
        serve()
    else:
        print(f"{client(int(sys.argv[2])):.1f}")

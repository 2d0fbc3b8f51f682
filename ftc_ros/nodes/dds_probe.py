"""One DDS hop measured: a std_msgs/Header between two DDS participants of this process, what the
machine check of a realtime plant (:mod:`ftc_ros.run.machine`) weighs beside a busy thread's lost
periods."""

from __future__ import annotations

import threading
import time

import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Header


def dds_hop_ms(domain_id: int, count: int = 200, timeout: float = 2.0) -> tuple[float, float] | None:
    """(p50, p99) in ms of one std_msgs/Header between two DDS participants of this process (two
    fresh contexts on ``domain_id``, hidden nodes, a hidden topic); None when they do not find each
    other within ``timeout`` s or the whole measurement takes more than ``timeout`` + 3 s (it runs
    in a daemon thread: a stuck middleware cannot hold the caller). The machine check of a realtime
    plant (:mod:`ftc_ros.run.machine`)."""
    result: list = []
    worker = threading.Thread(target=lambda: result.append(_dds_hops(domain_id, count, timeout)), daemon=True)
    worker.start()
    worker.join(timeout + 3.0)
    return result[0] if result else None


def _dds_hops(domain_id: int, count: int, timeout: float) -> tuple[float, float] | None:
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
    contexts = [rclpy.Context(), rclpy.Context()]
    for context in contexts:
        rclpy.init(context=context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
    arrived, got, stop = [], threading.Event(), threading.Event()
    executor = SingleThreadedExecutor(context=contexts[1])
    try:
        tx = rclpy.create_node("_ftc_machine_tx", context=contexts[0])
        rx = rclpy.create_node("_ftc_machine_rx", context=contexts[1])
        rx.create_subscription(Header, "/_ftc_machine_probe", lambda _m: (arrived.append(time.perf_counter()),
                                                                          got.set()), qos)
        pub = tx.create_publisher(Header, "/_ftc_machine_probe", qos)
        executor.add_node(rx)

        def spin() -> None:
            while not stop.is_set():
                executor.spin_once(timeout_sec=0.01)
        spinner = threading.Thread(target=spin, daemon=True)
        spinner.start()
        deadline = time.perf_counter() + timeout
        while pub.get_subscription_count() < 1 and time.perf_counter() < deadline:
            time.sleep(0.005)
        hops = []
        for _ in range(count if pub.get_subscription_count() else 0):
            got.clear()
            sent = time.perf_counter()
            pub.publish(Header())
            if got.wait(0.1):
                hops.append(arrived[-1] - sent)
        stop.set()
        spinner.join(timeout=1.0)
        return (float(np.percentile(hops, 50)) * 1e3, float(np.percentile(hops, 99)) * 1e3) if hops else None
    finally:
        stop.set()
        executor.shutdown(timeout_sec=1.0)
        for context in contexts:
            rclpy.shutdown(context=context)

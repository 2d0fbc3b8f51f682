"""A command-line session on the graph: rclpy started, one helper node, a service call with a
deadline. What ``ftc-ros param`` and ``ftc-ros lifecycle`` share, in place of ros2cli's.

A node that has just started is discovered within about a second, one that started earlier at its
next announcement (up to about 3 s with Fast DDS here); waiting for a service within the command's
deadline covers both, where ``ros2 param`` without its daemon can say "Node not found" at once.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator


@contextlib.contextmanager
def session(name: str) -> Iterator[tuple]:
    """``(rclpy, helper node)`` for the ``with`` block; rclpy shut down after it, whatever happens."""
    import rclpy
    rclpy.init()
    helper = rclpy.create_node(name)
    try:
        yield rclpy, helper
    finally:
        helper.destroy_node()
        rclpy.shutdown()


def wait(rclpy, helper, future, timeout: float):
    """The result of ``future``, spinning ``helper``; TimeoutError after ``timeout`` s."""
    rclpy.spin_until_future_complete(helper, future, timeout_sec=timeout)
    if not future.done():
        raise TimeoutError("the node did not answer in time")
    return future.result()


def call(rclpy, helper, srv_type, service: str, request, timeout: float):
    """One call of ``service`` (waited for up to ``timeout`` s: the node may not be discovered yet)."""
    client = helper.create_client(srv_type, service)
    try:
        if not client.wait_for_service(timeout_sec=timeout):
            raise TimeoutError(f"service {service} not found (it did not answer in {timeout:g} s: is the node "
                               "running, on this ROS_DOMAIN_ID?)")
        return wait(rclpy, helper, client.call_async(request), timeout)
    finally:
        helper.destroy_client(client)

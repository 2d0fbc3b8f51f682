"""Simulation time as integer nanoseconds, so that every process computes the same float t.

Sample k of a run with control period Ts is at ``k * period_ns`` nanoseconds; its time in
seconds is always ``ns_to_seconds(k * period_ns)``. The ROS nodes, which receive stamps
(sec, nanosec), use the same conversion, so they see bit-identical t to ``ftc-ros simulate``.
"""

NS_PER_S = 1_000_000_000


def seconds_to_ns(seconds: float) -> int:
    """Round a duration in seconds to integer nanoseconds."""
    return int(round(seconds * NS_PER_S))


def ns_to_seconds(ns: int) -> float:
    """The one conversion from nanoseconds to float seconds."""
    return ns / NS_PER_S


def stamp_to_ns(sec: int, nanosec: int) -> int:
    """builtin_interfaces/Time fields to nanoseconds."""
    return sec * NS_PER_S + nanosec


def ns_to_stamp(ns: int) -> tuple[int, int]:
    """Nanoseconds to (sec, nanosec)."""
    return divmod(ns, NS_PER_S)


def stamp_ns(stamp) -> int:
    """A ``builtin_interfaces/Time`` or ``Duration`` (anything with ``sec`` and ``nanosec``) to ns.

    The one decoder of stamps: rclpy messages and messages decoded from a bag alike.
    """
    return stamp_to_ns(stamp.sec, stamp.nanosec)

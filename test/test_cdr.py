"""The fast JointState decoder agrees with rclpy's serializer."""

import numpy as np
import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from ftc_ros.nodes.cdr import CdrError, parse_joint_state

RNG = np.random.default_rng(11)


@pytest.mark.parametrize("n,frame", [(3, ""), (1, "base_link"), (7, "x"), (0, "")])
def test_matches_rclpy(n, frame):
    msg = JointState(name=[f"joint_{i}" * (i + 1) for i in range(n)], position=RNG.normal(size=n).tolist(),
                     velocity=RNG.normal(size=n).tolist(), effort=RNG.normal(size=max(0, n - 1)).tolist())
    msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id = 12, 345678901, frame
    view = parse_joint_state(serialize_message(msg))
    assert view.stamp_ns == 12_345_678_901 and view.name == list(msg.name)
    assert np.array_equal(view.position, msg.position) and np.array_equal(view.velocity, msg.velocity)
    assert np.array_equal(view.effort, msg.effort)


def test_truncated_bytes_are_an_error():
    data = serialize_message(JointState(name=["a", "b"], position=[1.0, 2.0]))
    with pytest.raises(CdrError):
        parse_joint_state(data[:-9])

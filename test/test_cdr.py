"""The fast JointState decoder agrees with rclpy's serializer."""

import numpy as np
import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from ftc_ros.wire.cdr import CdrError, parse_joint_state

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


def test_trajectory_decoder_matches_rclpy():
    from builtin_interfaces.msg import Duration
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from ftc_ros.wire.cdr import parse_joint_trajectory
    msg = JointTrajectory(joint_names=["a", "bb", "ccc"])
    msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id = 3, 5, "world"
    values = RNG.normal(size=(7, 3, 3))
    for i, (p, v, a) in enumerate(values):
        msg.points.append(JointTrajectoryPoint(positions=p.tolist(), velocities=v.tolist(), accelerations=a.tolist(),
                                               effort=[1.0] * (i % 2), time_from_start=Duration(sec=i, nanosec=7 * i)))
    view = parse_joint_trajectory(serialize_message(msg))
    assert view.stamp_ns == 3_000_000_005 and view.joint_names == ["a", "bb", "ccc"]
    assert view.time_from_start_ns.tolist() == [i * 1_000_000_000 + 7 * i for i in range(7)]
    assert np.array_equal(view.positions, values[:, 0]) and np.array_equal(view.accelerations, values[:, 2])
    with pytest.raises(CdrError):
        parse_joint_trajectory(serialize_message(msg)[:150])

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


@pytest.mark.parametrize("n,frame", [(3, ""), (1, "base_link"), (7, "/controller#4242"), (0, "")])
@pytest.mark.parametrize("sizes", [(1, 1, 1), (1, 1, 0), (0, 0, 1), (1, 0, 0)])
def test_encoder_is_read_back_by_rclpy_and_by_our_decoder(n, frame, sizes):
    from rclpy.serialization import deserialize_message

    from ftc_ros.wire.cdr import JointStateEncoder
    names = [f"j{'x' * i}" for i in range(n)]   # every name length mod 4: the padding between them
    arrays = [RNG.normal(size=n * k).tolist() for k in sizes]
    stamp = 7_999_999_999
    data = JointStateEncoder(names, frame).encode(stamp, *arrays)
    back = deserialize_message(data, JointState)
    assert (back.header.stamp.sec, back.header.stamp.nanosec, back.header.frame_id) == (7, 999_999_999, frame)
    assert list(back.name) == names
    assert [list(back.position), list(back.velocity), list(back.effort)] == arrays
    view = parse_joint_state(data)
    assert (view.stamp_ns, view.frame_id, view.name) == (stamp, frame, names)
    assert [view.position.tolist(), view.velocity.tolist(), view.effort.tolist()] == arrays


def test_decoder_keeps_senders_apart():
    """The decoder caches a sender's frame_id and names by their bytes: two senders interleaved, and one
    whose names change but not their lengths, are each decoded as sent."""
    def serialized(names, frame, value):
        msg = JointState(name=names, position=[value] * len(names))
        msg.header.frame_id = frame
        return serialize_message(msg)
    a, b, c = serialized(["a1", "a2"], "/x#1", 1.0), serialized(["b1", "b2"], "/y#2", 2.0), \
        serialized(["a1", "a3"], "/x#1", 3.0)
    for data, names, frame, value in [(a, ["a1", "a2"], "/x#1", 1.0), (b, ["b1", "b2"], "/y#2", 2.0),
                                      (a, ["a1", "a2"], "/x#1", 1.0), (c, ["a1", "a3"], "/x#1", 3.0)]:
        view = parse_joint_state(data)
        assert (view.name, view.frame_id, view.position.tolist()) == (names, frame, [value, value])
    with pytest.raises(CdrError):
        parse_joint_state(a[:20])   # cut inside the names

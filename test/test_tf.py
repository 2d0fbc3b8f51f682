"""/tf and /tf_static on the graph where tf2_msgs is installed (the set-up builds it: interfaces/), as
robot_state_publisher publishes them: from the plant, in lockstep and realtime, at the clock's rate,
and recorded from the graph into the bag."""

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from ftc_ros.arm.kinematics import LinkPoses
from ftc_ros.arm.resources import default_urdf
from ftc_ros.nodes.common import from_stamp

tf2 = pytest.importorskip("tf2_msgs.msg", reason="tf2_msgs was not built here (no cmake or compiler at set-up)")


def pose_of(msg, link: str):
    """base -> ``link`` composed from one TFMessage's transforms."""
    import pinocchio as pin
    by_child = {t.child_frame_id: t for t in msg.transforms}
    pose = pin.SE3.Identity()
    while link in by_child:
        t = by_child[link]
        tr, r = t.transform.translation, t.transform.rotation
        pose = pin.SE3(pin.Quaternion(r.w, r.x, r.y, r.z).toRotationMatrix(), np.array([tr.x, tr.y, tr.z])) * pose
        link = t.header.frame_id
    return pose


@pytest.mark.parametrize("mode", ["lockstep", "realtime"])
def test_the_plant_publishes_tf_at_the_clocks_rate_and_tf_static_latched(graph, tmp_path, mode):
    tf = graph.watch("/tf", tf2.TFMessage)
    static = graph.watch("/tf_static", tf2.TFMessage)   # transient local: the plant's one message
    states, clock = graph.watch("/joint_states", JointState), graph.watch("/clock", Clock)
    bag = tmp_path / "bag"
    if mode == "lockstep":
        graph.start("recorder_node", "-p", f"output:={bag}", "-p", "use_sim_time:=true")
        _, plant = graph.start_loop("ftsmc", observers=2, duration=0.5)   # the recorder and this test
    else:
        _, plant = graph.start_loop("ftsmc", plant=("-p", "mode:=realtime"), observers=1, duration=0.5)
    assert plant.wait(timeout=120) == 0, graph.logs()
    graph.wait_for(lambda: len(tf) >= 45 and static, 30, "/tf at 100 Hz and /tf_static")
    assert {t.child_frame_id for t in static[0].transforms} | {t.child_frame_id for t in tf[0].transforms} >= {
        "link1", "link2", "link3"}
    by_stamp = {from_stamp(m.header.stamp): m for m in states}
    stamps = [from_stamp(m.transforms[0].header.stamp) for m in tf]
    # with each /clock: clock_period 0.01 s, every 10th state, and a state re-sent (a busy machine's lockstep
    # left it unanswered for a while, or realtime waits at t = 0): the time told again
    off_grid = {s for s in stamps if s % 10_000_000}
    graph.wait_for(lambda: clock and from_stamp(clock[-1].clock) >= max(stamps), 30, "the /clock messages")
    assert off_grid <= {from_stamp(m.clock) for m in clock}, sorted(off_grid)[:5]
    poses, checked = LinkPoses(default_urdf()), 0
    for msg, stamp in zip(tf, stamps):
        if stamp in by_stamp:
            q = np.array(by_stamp[stamp].position)
            assert pose_of(msg, "link3").isApprox(poses.world_pose("link3", q), 1e-12)
            checked += 1
    assert checked >= 10
    if mode == "lockstep":   # the recorder took them from the graph: the plant's messages, its rate
        graph.runner.stop([r for r in graph.runner.procs if r.startswith("recorder_node")])
        with open(next(bag.glob("*.mcap")), "rb") as f:
            summary = make_reader(f).get_summary()
        counts = {summary.channels[c].topic: n for c, n in summary.statistics.channel_message_counts.items()}
        assert counts["/tf_static"] == 1 and counts["/tf"] >= 50 and counts["/joint_states"] >= 501
        told = {"/tf": [], "/clock": []}
        for m in read_ros2_messages(str(next(bag.glob("*.mcap"))), topics=list(told)):
            told[m.channel.topic].append(from_stamp(m.ros_msg.clock if m.channel.topic == "/clock"
                                                    else m.ros_msg.transforms[0].header.stamp))
        first = told["/tf"][0]   # the recorder's /tf reader may match a message after its /clock reader
        assert first <= 10_000_000 and told["/tf"] == [s for s in told["/clock"] if s >= first]   # one with each

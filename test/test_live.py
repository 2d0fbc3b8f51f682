"""The arm the ROS way (/robot_description, /tf), sim-time bags, and the live view with a real
Foxglove-protocol client on a real DDS graph."""

import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory
from sensor_msgs.msg import JointState

from ftc_ros.arm.kinematics import LinkPoses
from ftc_ros.arm.resources import default_urdf
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.cdr import parse_joint_state
from ftc_ros.wire.tfmsg import TF_TYPE, encode_tf, tf_schema_text

pytest.importorskip("websockets")
from ftc_ros.wire.live_client import LiveClient  # noqa: E402
from ftc_ros.wire.live_server import LiveServer  # noqa: E402


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def tf_decoder():
    return DecoderFactory().decoder_for("cdr", Schema(id=1, name=TF_TYPE, encoding="ros2msg",
                                                      data=tf_schema_text().encode()))


def chain_pose(msg, poses: LinkPoses, link: str):
    """base -> ``link`` composed from the TFMessage's transforms (as a tf2 listener would)."""
    import pinocchio as pin
    by_child = {t.child_frame_id: t for t in msg.transforms}
    pose = pin.SE3.Identity()
    while link in by_child:
        t = by_child[link]
        tr, r = t.transform.translation, t.transform.rotation
        step = pin.SE3(pin.Quaternion(r.w, r.x, r.y, r.z).toRotationMatrix(), np.array([tr.x, tr.y, tr.z]))
        pose, link = step * pose, t.header.frame_id
    return pose


def test_tf_chains_to_pinocchios_forward_kinematics():
    poses = LinkPoses(default_urdf())
    decode = tf_decoder()
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-2, 2, size=3)
        msg = decode(encode_tf(poses.moving_transforms(q), 1_234_000_000))
        assert [t.header.stamp.sec for t in msg.transforms] == [1, 1, 1]
        for link in ("link1", "link2", "link3"):
            assert chain_pose(msg, poses, link).isApprox(poses.world_pose(link, q), 1e-12)


def test_tf_encoder_pads_every_frame_name_length():
    """Frame names of every length mod 4 (the padding before each pose's doubles), read back by mcap_ros2;
    the recorder's per-state path (TfDeriver) gives the same bytes as encode_tf."""
    from ftc_ros.arm.kinematics import TfDeriver
    from ftc_ros.wire.cdr import JointStateView
    from ftc_ros.wire.tfmsg import Transform
    decode = tf_decoder()
    names = ["a", "bb", "ccc", "dddd", "eeeee"]
    transforms = [Transform(p, c, (0.1 * i, -0.2, 0.3), (0.0, 0.0, 0.6, 0.8)) for i, (p, c) in
                  enumerate(zip(names, names[1:] + ["f"]))]
    msg = decode(encode_tf(transforms, 7_000_000_005))
    assert [(t.header.frame_id, t.child_frame_id) for t in msg.transforms] == [(t.parent, t.child) for t in transforms]
    assert [(t.transform.translation.x, t.transform.rotation.z, t.header.stamp.nanosec) for t in msg.transforms] == \
        [(0.1 * i, 0.6, 5) for i in range(5)]
    deriver = TfDeriver()
    deriver.start(default_urdf().read_text())
    q = np.array([0.3, -0.7, 1.1])
    state = JointStateView(42, "", deriver.names, q, q, q)
    assert deriver.encode(state) == encode_tf(deriver.poses.moving_transforms(q), 42)


def test_the_live_view_serves_the_graph_and_a_leaving_client_changes_nothing(graph):
    port = free_port()
    states = graph.watch("/joint_states", JointState)
    graph.start("foxglove_node", "-p", f"port:={port}")
    client = LiveClient(f"ws://127.0.0.1:{port}", ["/joint_states", "/tf", "/robot_description", "/clock"])
    deadline = time.monotonic() + 30
    while not client.connected.wait(0.2):
        assert time.monotonic() < deadline, graph.logs()
    assert client.subprotocol == "foxglove.websocket.v1" and "parameters" in client.server_info["capabilities"]
    ch = client.channels["/joint_states"]
    assert ch["encoding"] == "cdr" and ch["schemaEncoding"] == "ros2msg"
    assert ch["schemaName"] == "sensor_msgs/msg/JointState"
    assert client.channels["/tf"]["schemaName"] == TF_TYPE and "MSG: geometry_msgs/TransformStamped" in \
        client.channels["/tf"]["schema"]
    _, plant = graph.start_loop("ftsmc", plant=("-p", "fault.onset:=0.5"), observers=2, duration=1.5)
    graph.wait_for(lambda: len(client.messages["/joint_states"]) > 300, 60, "states at the client")
    client.close()   # a client that leaves in the middle of the run
    assert plant.wait(timeout=120) == 0, graph.logs()
    sim = simulate(Scenario.paper("ftsmc", duration=1.5, **{"fault.onset": 0.5}))
    graph.wait_for(lambda: len({m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in states}) >= 1501, 10)
    by_stamp = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m for m in states}
    assert np.array_equal(np.array([by_stamp[k].position for k in sorted(by_stamp)]), sim.q)   # unchanged
    received = [parse_joint_state(data) for _, data in client.messages["/joint_states"]]
    for msg in received:   # the CDR the plant sent, passed through: the same values
        assert np.array_equal(msg.position, by_stamp[msg.stamp_ns].position)
    log_times = [t for t, _ in client.messages["/joint_states"]]
    assert log_times == sorted(log_times) and log_times[-1] == received[-1].stamp_ns   # sim time
    from ftc_ros.wire.tfmsg import parse_string
    assert parse_string(client.messages["/robot_description"][0][1]) == default_urdf().read_text()
    poses, decode = LinkPoses(default_urdf()), tf_decoder()
    for _, data in client.messages["/tf"][::50]:
        msg = decode(data)
        stamp = msg.transforms[0].header.stamp.sec * 10**9 + msg.transforms[0].header.stamp.nanosec
        q = np.array(by_stamp[stamp].position)
        assert chain_pose(msg, poses, "link3").isApprox(poses.world_pose("link3", q), 1e-12)
    assert client.times and max(client.times) <= 1_500_000_000


def test_parameters_from_foxglove_go_through_the_nodes_own_checks(graph):
    port = free_port()
    graph.start("controller_node", "-p", "use_sim_time:=true")
    graph.start("plant_node", "-p", "duration:=0.0")
    graph.start("foxglove_node", "-p", f"port:={port}", "-p", "writable:=['/controller.control_law']")
    client = LiveClient(f"ws://127.0.0.1:{port}", [])
    assert client.connected.wait(30), graph.logs()

    def values():   # the answer to this request (its id): waited for, not slept on
        request = f"g{time.monotonic()}"
        client.send({"op": "getParameters", "parameterNames": [], "id": request})
        graph.wait_for(lambda: any(m["op"] == "parameterValues" and m.get("id") == request for m in client.json),
                       30, "the parameters' answer")
        got = [m for m in client.json if m["op"] == "parameterValues" and m.get("id") == request]
        return {p["name"]: p.get("value") for m in got for p in m["parameters"]}

    def status(text):
        return lambda: any(m["op"] == "status" and text in m["message"] for m in client.json)
    graph.wait_for(lambda: values().get("/controller.control_law") == "nn_stsmc", 30, "the parameters listed")
    graph.wait_for(lambda: "/plant.fault.onset" in values(), 30, "the plant's parameters listed too")
    client.send({"op": "setParameters", "parameters": [{"name": "/controller.control_law", "value": "pid"}],
                 "id": "s1"})
    graph.wait_for(status("valid laws"), 20, "the refusal's reason")
    assert graph.get_param("/controller", "control_law") == "nn_stsmc"
    client.send({"op": "setParameters", "parameters": [{"name": "/controller.control_law", "value": "aftc_stsmc"},
                                                       {"name": "/plant.fault.onset", "value": 7},
                                                       {"name": "/controller.max_effort", "value": 1e9}], "id": "s2"})
    graph.wait_for(lambda: graph.get_param("/controller", "control_law") == "aftc_stsmc", 20, "the law switched")
    graph.wait_for(status("/plant.fault.onset: not writable"), 20, "the fault refused")
    graph.wait_for(status("/controller.max_effort: not writable"), 20, "the guard refused")
    assert graph.get_param("/plant", "fault.onset") == 5.0 and graph.get_param("/controller", "max_effort") == 1e6
    client.close()


def test_the_live_view_is_read_only_by_default_and_refuses_foreign_origins(graph):
    port = free_port()
    graph.start("controller_node", "-p", "use_sim_time:=true")
    graph.start("foxglove_node", "-p", f"port:={port}")
    graph.wait_for(lambda: "clients may set: none (read-only)" in graph.logs(), 30, "the live view serving")
    evil = LiveClient(f"ws://127.0.0.1:{port}", [], origin="http://evil.example", connect_timeout=5)
    assert evil.ended.wait(30) and "403" in str(evil.error) and not evil.connected.is_set()
    for subprotocol, origin in (("foxglove.sdk.v1", None), ("foxglove.websocket.v1", "https://app.foxglove.dev")):
        client = LiveClient(f"ws://127.0.0.1:{port}", [], subprotocol=subprotocol, origin=origin)
        assert client.connected.wait(30) and client.subprotocol == subprotocol, client.error
        client.send({"op": "setParameters", "parameters": [{"name": "/controller.control_law", "value": "ftsmc"}]})
        graph.wait_for(lambda c=client: any("not writable" in m.get("message", "") for m in c.json), 20, "refused")
        client.close()
    assert graph.get_param("/controller", "control_law") == "nn_stsmc"
    assert "refused a live-view connection from Origin 'http://evil.example'" in graph.logs()


def test_a_parameter_request_nobody_answers_stalls_neither_the_stream_nor_other_clients():
    import concurrent.futures
    never: list[concurrent.futures.Future] = []

    def set_parameter(name, value):
        never.append(concurrent.futures.Future())   # a node that does not answer
        return never[-1]
    server = LiveServer("t", "127.0.0.1", 0, origins=["none"], backlog=100, get_parameters=lambda names: {},
                        set_parameter=set_parameter, set_timeout=2.0)
    try:
        channel = server.add_channel("/x", "std_msgs/msg/String", "string data")
        asking, watching = (LiveClient(f"ws://127.0.0.1:{server.port}", ["/x"]) for _ in range(2))
        assert asking.connected.wait(10) and watching.connected.wait(10)
        asking.send({"op": "setParameters", "parameters": [{"name": "/ghost.x", "value": 1}]})
        deadline = time.monotonic() + 30
        while not never:
            assert time.monotonic() < deadline
            time.sleep(0.01)
        for i in range(50):                       # the stream while the request waits
            server.log(channel, b"%d" % i, i)
            server.flush()
        for c in (asking, watching):
            while len(c.messages["/x"]) < 50:
                assert time.monotonic() < deadline and not never[0].cancelled(), "the stream stalled"
                time.sleep(0.01)
        while not any("no answer in 2 s" in m.get("message", "") for m in asking.json):
            assert time.monotonic() < deadline
            time.sleep(0.01)
        assert never[0].cancelled() and watching.connected.is_set() and not watching.ended.is_set()
    finally:
        server.stop()


def test_a_port_in_use_is_a_clear_error_and_a_non_zero_exit(graph):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        res = subprocess.run([sys.executable, "-m", "ftc_ros.nodes.foxglove_node", "--ros-args", "-p",
                              f"port:={port}"], capture_output=True, text=True, timeout=60, env=graph.env)
    assert res.returncode == 2 and f"cannot serve Foxglove on 127.0.0.1:{port}" in res.stderr
    assert "Traceback" not in res.stderr


def test_the_layout_is_shipped_and_names_only_topics_the_stack_publishes():
    import json
    import re
    from pathlib import Path

    from ftc_ros.wire.topics import DERIVED_TOPICS, RUN_TOPICS
    root = Path(__file__).resolve().parents[1]
    layout = json.loads((root / "foxglove" / "ftc_ros.json").read_text())
    text = json.dumps(layout["configById"])
    topics = set(re.findall(r'"(/[a-z_/]+?)(?:\.|")', text)) - {"/"}
    assert topics and topics <= set(RUN_TOPICS) | set(DERIVED_TOPICS), topics - set(RUN_TOPICS)
    panels = set(re.findall(r'"([A-Za-z0-9]+![a-z]+)"', json.dumps(layout["layout"])))
    assert panels == set(layout["configById"])   # every panel placed, none missing
    assert 'glob("foxglove/*.json")' in (root / "setup.py").read_text()   # installed to share/ftc_ros/foxglove


def test_the_layout_is_generated_for_the_robot_that_runs(tmp_path):
    """The shipped layout is the generator's output for the 3-DOF arm; a 6-joint robot gets 6 lines in every
    per-joint plot (``ftc-ros layout --robot ur5``), the non-indexed panels unchanged."""
    import json
    import subprocess
    import sys

    from ftc_ros.results.layout import layout_for, template_path
    shipped = json.loads(template_path().read_text())
    assert layout_for(3) == shipped
    six = layout_for(6)
    for name, config in shipped["configById"].items():
        if "paths" in config:
            assert len(six["configById"][name]["paths"]) == 2 * len(config["paths"]), name
    assert {p["value"] for p in six["configById"]["Plot!errors"]["paths"]} == {
        f"/controller/tracking_error.position[{i}]" for i in range(6)}
    assert six["layout"] == shipped["layout"] and six["configById"]["3D!arm"] == shipped["configById"]["3D!arm"]
    from ftc_ros.arm.resources import robot_urdf
    try:
        robot_urdf("ur5")
    except (FileNotFoundError, ValueError):
        pytest.skip("example-robot-data (the studies extra) is not installed")
    out = tmp_path / "ur5.json"
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "layout", "--robot", "ur5", "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "(6 joints)" in res.stderr, res.stderr
    assert json.loads(out.read_text()) == six

"""Record, replay and report: MCAP bags written as rosbag2 writes them."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap_ros2.reader import read_ros2_messages
from rosgraph import left_behind, marked_env, marked_processes
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from ftc_ros.bag.reader import read_metadata, read_run
from ftc_ros.nodes.common import from_stamp
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

DURATION, ONSET = 1.5, 0.5


def experiment(out: Path, *args: str, env=None, timeout=240):
    return subprocess.run([sys.executable, "-m", "ftc_ros.cli", "experiment", "--out", str(out), *args],
                          capture_output=True, text=True, timeout=timeout, env=env)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    out = tmp_path_factory.mktemp("exp")
    res = experiment(out, "--laws", "aftc_stsmc", "--duration", str(DURATION), "--set", f"fault.onset={ONSET}")
    assert res.returncode == 0, res.stderr[-3000:]
    return out, res


def test_bag_deserializes_completely(recorded):
    out, _ = recorded
    bag = out / "aftc_stsmc" / "bag"
    topics = {}
    for m in read_ros2_messages(str(bag / "bag_0.mcap")):
        topics[m.channel.topic] = topics.get(m.channel.topic, 0) + 1
    for t in ("/clock", "/joint_states", "/joint_commands", "/reference", "/fault_status",
              "/controller/sliding_surface", "/controller/observer_estimate"):
        assert topics.get(t, 0) > 0, t


def test_every_published_state_is_in_the_bag(recorded):
    out, _ = recorded
    summary = json.loads((out / "aftc_stsmc" / "plant_summary.json").read_text())   # the run as data
    steps, published = summary["steps"], summary["published_states"]   # re-sends of an unanswered state too
    assert summary["state"] == "done" and summary["refused"] == 0
    run = read_run(out / "aftc_stsmc" / "bag")
    assert steps + 1 == run.samples == 1501
    assert run.counts["/joint_states"] == published >= steps + 1   # nothing lost


def test_file_has_the_rosbag2_shape(recorded):
    out, _ = recorded
    path = out / "aftc_stsmc" / "bag" / "bag_0.mcap"
    with open(path, "rb") as f:
        reader = make_reader(f)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
    assert summary is not None and summary.chunk_indexes          # finished and indexed (SIGINT)
    for ch in summary.channels.values():
        assert ch.message_encoding == "cdr"
        qos = yaml.safe_load(ch.metadata["offered_qos_profiles"])
        assert qos[0]["reliability"] in (1, 2) and "durability" in qos[0]
        assert ch.metadata["topic_type_hash"].startswith("RIHS01_")
    schemas = {s.name: s for s in summary.schemas.values()}
    js = schemas["sensor_msgs/msg/JointState"]
    assert js.encoding == "ros2msg"
    assert b"MSG: std_msgs/Header" in js.data and b"MSG: builtin_interfaces/Time" in js.data
    info = yaml.safe_load((out / "aftc_stsmc" / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["storage_identifier"] == "mcap" and info["relative_file_paths"] == ["bag_0.mcap"]


def test_metadata_round_trips(recorded):
    out, _ = recorded
    meta = read_metadata(out / "aftc_stsmc" / "bag")
    run = meta["ftc_ros"]
    assert run["control_law"] == "aftc_stsmc"
    plant = yaml.safe_load(run["parameters/plant"])
    ctrl = yaml.safe_load(run["parameters/controller"])
    assert plant["fault.onset"] == ONSET and plant["fault.rho.amplitude"] == 0.5 and plant["uncertainty.enabled"]
    assert ctrl["aftc_stsmc.k1"] == [80.0, 80.0, 110.0] and ctrl["control_law"] == "aftc_stsmc"
    assert "urdf" in run and yaml.safe_load(meta["rosbag2"]["serialized_metadata"])


def test_report_from_bag_equals_simulate(recorded, tmp_path):
    out, _ = recorded
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "report", str(out / "aftc_stsmc" / "bag"), "--json",
                          "--plots", str(tmp_path)], capture_output=True, text=True, timeout=120, check=True)
    import json
    ours = json.loads(res.stdout)["runs"][0]
    sim = simulate(Scenario.paper("aftc_stsmc", duration=DURATION, **{"fault.onset": ONSET})).summary()
    assert ours["samples"] == sim["samples"]
    for j in sim["mse"]:
        assert ours["mse"][j] == pytest.approx(sim["mse"][j], rel=1e-9)
    assert (tmp_path / "fig3_tracking_errors.png").stat().st_size > 10_000 and (tmp_path / "report.md").exists()


def test_play_republishes_everything_in_order_with_timing(recorded, graph):
    out, _ = recorded
    bag = out / "aftc_stsmc" / "bag"
    recorded_states = read_run(bag)
    got = graph.watch("/joint_states", JointState)
    with open(bag / "bag_0.mcap", "rb") as f:
        times = [m.log_time for _, _, m in make_reader(f).iter_messages(topics=["/joint_states"])]
    span = (max(times) - min(times)) / 1e9
    rate = 1.5
    report = out / "play_report.yaml"
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "play", str(bag), "--rate", str(rate),
                          "--topics", "/joint_states", "--wait-for-subscribers", "1", "--report", str(report)],
                         env=graph.env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    expected = recorded_states.counts["/joint_states"]
    graph.wait_for(lambda: len(got) >= expected, 10, f"all {expected} replayed states (player: {res.stderr[-200:]})")
    stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in got]
    assert stamps == sorted(stamps) and len(stamps) == recorded_states.counts["/joint_states"]
    by_stamp = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: list(m.position) for m in got}
    assert np.array_equal(np.array([by_stamp[k] for k in sorted(by_stamp)]), recorded_states.q)
    # never ahead of the recorded timing, by the player's own clock (a busy machine only delays it; the
    # observer's callback times are no measure: a late first callback shortens their span)
    played = yaml.safe_load(report.read_text())
    assert played["sent"] == expected and played["wall_s"] >= 0.98 * span / rate


def test_play_replays_a_whole_bag_and_skips_types_not_installed(recorded, graph):
    """Every bag carries /tf (tf2_msgs): where it is not installed, play says so in one line and plays the rest;
    where it is (the set-up builds it), /tf is replayed too.
    It loops until this test has heard the bag's last state (its 1 s for discovery is no promise on a busy
    machine: a pass that ends before the player matched our subscriber reaches nobody), then stops on SIGINT."""
    bag = recorded[0] / "aftc_stsmc" / "bag"
    got = graph.watch("/joint_states", JointState)
    try:   # built at set-up (interfaces/): then /tf and /tf_static are replayed with the rest
        from tf2_msgs.msg import TFMessage
        tf = graph.watch("/tf", TFMessage)
    except ImportError:
        tf = None
    proc = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "play", str(bag), "--rate", "4", "--loop"],
                            env=graph.env, stderr=subprocess.PIPE, text=True)
    last = read_run(bag).t[-1]
    try:
        graph.wait_for(lambda: any(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 >= last - 1e-9 for m in got[:]),
                       60, "the replay to reach the bag's last state")
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0 and "Traceback" not in err, err
    if tf is None:
        assert err.count("skipping /tf (tf2_msgs/msg/TFMessage)") == 1, err   # said once, not per pass
    else:
        assert "skipping" not in err and tf and {t.child_frame_id for t in tf[-1].transforms} >= {"link1", "link3"}


def _recorder_with_publisher(graph, tmp_path, chunk_size):
    rec = graph.start("recorder_node", "-p", f"output:={tmp_path / 'b'}", "-p", f"chunk_size:={chunk_size}",
                      "-p", "parameter_nodes:=['/nobody']")
    progress = graph.watch("/recorder/progress", Header)   # the newest /joint_states the recorder has written
    pub = graph.publisher("/joint_states", JointState)
    graph.wait_for(lambda: pub.get_subscription_count() >= 1, 20, "recorder subscription")
    for k in range(3000):
        msg = JointState(name=["joint1", "joint2", "joint3"], position=[k * 1e-3, 0.0, 0.0])
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(k * 1_000_000, 10**9)
        pub.publish(msg)
        if k % 20 == 0:
            time.sleep(0.01)   # the publisher's pace, about 2,000 messages/s: the lockstep loop's rate
    last = 2999 * 1_000_000
    graph.wait_for(lambda: progress and from_stamp(progress[-1].stamp) >= last, 60, "the recorder to write them all")
    return rec


def test_sigterm_finishes_an_indexed_file(graph, tmp_path):
    rec = _recorder_with_publisher(graph, tmp_path, 128 * 1024)
    rec.send_signal(signal.SIGTERM)
    assert rec.wait(timeout=20) in (0, -signal.SIGTERM)
    with open(tmp_path / "b" / "b_0.mcap", "rb") as f:
        reader = make_reader(f)
        assert reader.get_summary().statistics.channel_message_counts
        n = sum(1 for _ in reader.iter_messages(topics=["/joint_states"]))
    assert n == 3000


def test_sigkill_leaves_a_readable_file_up_to_the_last_chunk(graph, tmp_path):
    rec = _recorder_with_publisher(graph, tmp_path, 4096)
    rec.kill()
    rec.wait()
    messages = 0
    with open(tmp_path / "b" / "b_0.mcap", "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False).records:
                if type(record).__name__ == "Message":
                    messages += 1
        except Exception:  # noqa: BLE001 - the file ends mid-record: that is the point
            pass
    assert 2500 < messages <= 3000   # all but the chunk that was being filled


def test_experiment_with_a_crashing_child_fails_and_leaves_no_process(tmp_path):
    """A node that dies during the run (its configuration is checked before any starts, so the death is
    made here: the controller SIGKILLed once it runs) ends the experiment non-zero, naming it, and leaves
    no process behind."""
    env, marker = marked_env()
    proc = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "experiment", "--out", str(tmp_path), "--laws",
                             "ftsmc", "--duration", "600"], stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 120
    while not (found := marked_processes(marker, "controller_node")):
        assert time.monotonic() < deadline and proc.poll() is None, "no controller started"
        time.sleep(0.1)
    os.kill(found[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode != 0 and "controller_node" in err, err[-2000:]
    assert left_behind(marker) == []


def test_the_rosbags_library_reads_the_bag(recorded):
    """A third-party reader (rosbags, as used with Foxglove-style tooling) opens the bag directory."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    out, _ = recorded
    counts = {}
    with AnyReader([out / "aftc_stsmc" / "bag"], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, _, raw in reader.messages():
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == "/joint_states":
                last = reader.deserialize(raw, conn.msgtype)
    assert counts["/joint_states"] >= 1501
    assert (last.header.stamp.sec, last.header.stamp.nanosec) == (1, 500_000_000)


def test_the_run_says_what_made_it(recorded):
    """Provenance: the full command (--laws, --set), the overrides, URDF digest, commit, domain id."""
    import hashlib
    out, _ = recorded
    run_yaml = yaml.safe_load((out / "aftc_stsmc" / "run.yaml").read_text())
    prov = run_yaml["provenance"]
    assert "--laws aftc_stsmc" in prov["command"] and f"--set fault.onset={ONSET}" in prov["command"]
    assert prov["overrides"] == {"fault.onset": ONSET} and run_yaml["overrides"] == [f"fault.onset={ONSET}"]
    assert prov["urdf_sha256"] == hashlib.sha256(Path(prov["urdf"]).read_bytes()).hexdigest()
    assert 1 <= int(prov["ros_domain_id"]) <= 101 and prov["machine"]["cpus"] >= 1
    assert prov["git_commit"] is None or len(prov["git_commit"]) >= 40
    bag_prov = yaml.safe_load(read_metadata(out / "aftc_stsmc" / "bag")["ftc_ros"]["provenance"])
    assert bag_prov["command"] == prov["command"]
    report = (out / "report.md").read_text()
    assert f"Made by `{prov['command']}`" in report and "not the paper's scenario" in report
    assert f"fault.onset = {ONSET}" in report and "/ not compared" in report


def test_the_bag_is_on_sim_time_and_carries_the_arm(recorded):
    """Log times are sim time (a 1.5 s run spans 1.5 s), /robot_description is in it, and /tf holds
    robot_state_publisher's link poses of the recorded states (Pinocchio FK): the plant's, at the clock's
    rate, where tf2_msgs is installed; derived for every state where it is not."""
    from ftc_ros.arm.kinematics import LinkPoses
    from ftc_ros.arm.resources import default_urdf
    out, _ = recorded
    bag = out / "aftc_stsmc" / "bag"
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["duration"]["nanoseconds"] == int(DURATION * 1e9)
    assert info["starting_time"]["nanoseconds_since_epoch"] == 0
    positions, tfs, clocks, described = {}, {}, set(), None
    for m in read_ros2_messages(str(bag / "bag_0.mcap")):
        if m.channel.topic == "/joint_states":
            stamp = m.ros_msg.header.stamp.sec * 10**9 + m.ros_msg.header.stamp.nanosec
            assert m.log_time_ns == stamp   # the sample's sim time
            positions[stamp] = np.array(m.ros_msg.position)
        elif m.channel.topic == "/tf":
            stamp = m.ros_msg.transforms[0].header.stamp
            tfs[stamp.sec * 10**9 + stamp.nanosec] = m.ros_msg
        elif m.channel.topic == "/robot_description":
            described = m.ros_msg.data
        elif m.channel.topic == "/clock":
            clocks.add(m.ros_msg.clock.sec * 10**9 + m.ros_msg.clock.nanosec)
    from ftc_ros.nodes.common import tf_on_graph
    assert described == default_urdf().read_text()
    if tf_on_graph():   # the plant's /tf (tf2_msgs built at set-up) goes out with each /clock: every 10 ms of sim
        # time, and with a state re-sent when a busy machine left it unanswered for a while (the time, told again)
        grid = {s for s in positions if s % 10_000_000 == 0}
        assert (sorted(grid - set(tfs)), sorted(set(tfs) ^ clocks)) == ([], [])   # none missing, none alone
    else:   # derived, with every state
        assert (sorted(set(positions) - set(tfs)), sorted(set(tfs) - set(positions))) == ([], [])
    poses = LinkPoses(default_urdf())
    for stamp in sorted(tfs)[::10]:
        by_child = {t.child_frame_id: t for t in tfs[stamp].transforms}
        rel = poses.moving_transforms(positions[stamp])
        for t in rel:
            got = by_child[t.child].transform
            assert np.allclose([got.translation.x, got.translation.y, got.translation.z], t.translation, atol=1e-15)
            assert np.allclose([got.rotation.x, got.rotation.y, got.rotation.z, got.rotation.w], t.rotation,
                               atol=1e-15)


def _rewrite_bag(src: Path, dst: Path, keep=lambda channel, message: True, metadata=lambda name, d: d) -> None:
    """The bag at ``src`` written again to ``dst`` with only the messages ``keep`` keeps and each metadata
    record as ``metadata`` returns it: a bag changed after recording."""
    from mcap.reader import make_reader
    from mcap.writer import Writer
    dst.mkdir()
    with open(next(src.glob("*.mcap")), "rb") as f, open(dst / "bag_0.mcap", "wb") as out:
        reader, writer = make_reader(f), Writer(out)
        writer.start(profile="ros2")
        summary = reader.get_summary()
        schemas = {sid: writer.register_schema(s.name, s.encoding, s.data) for sid, s in summary.schemas.items()}
        channels = {cid: writer.register_channel(c.topic, c.message_encoding, schemas[c.schema_id], c.metadata)
                    for cid, c in summary.channels.items()}
        for _, channel, m in reader.iter_messages():
            if keep(channel, m):
                writer.add_message(channels[m.channel_id], m.log_time, m.data, m.publish_time)
        for record in reader.iter_metadata():
            writer.add_metadata(record.name, metadata(record.name, dict(record.metadata)))
        writer.finish()


def _report(bag: Path, *args: str):
    return subprocess.run([sys.executable, "-m", "ftc_ros.cli", "report", str(bag), *args], capture_output=True,
                          text=True, timeout=120)


def test_report_counts_again_and_refuses_a_bag_whose_record_lies(recorded, tmp_path):
    """30 states removed, the stored completeness record kept: report recounts from the messages and
    refuses it (exit 2, naming the topic), where it used to trust the record and report rc 0."""
    out, _ = recorded
    seen = []

    def every_50th_state_dropped(channel, _message):
        if channel.topic != "/joint_states":
            return True
        seen.append(1)
        return len(seen) % 50 != 0
    _rewrite_bag(out / "aftc_stsmc" / "bag", tmp_path / "changed", every_50th_state_dropped)
    res = _report(tmp_path / "changed")
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    said = re.search(r"/joint_states: the record says (\d+) messages, the bag holds (\d+)", res.stderr)
    assert said and int(said.group(1)) - int(said.group(2)) == len(seen) // 50 == 30, res.stderr   # re-sends count
    assert "changed after it was recorded" in res.stderr


def test_a_bag_that_ends_before_its_run_says_how_much_it_holds(recorded, tmp_path):
    """A bag cut short (the first second of a 1.5 s run, no completeness record, as a killed recorder
    leaves it after reindex): report says how much of the run it holds, and refuses it unless
    --allow-gaps."""
    out, _ = recorded
    _rewrite_bag(out / "aftc_stsmc" / "bag", tmp_path / "short", lambda _c, m: m.log_time <= 1_000_000_000,
                 lambda name, d: {k: v for k, v in d.items() if k != "completeness"})
    res = _report(tmp_path / "short")
    assert res.returncode == 2 and "the bag holds 1.000 of 1.500 s of the run" in res.stderr, res.stderr
    allowed = _report(tmp_path / "short", "--allow-gaps", "--json")
    assert allowed.returncode == 0, allowed.stderr
    import json
    assert json.loads(allowed.stdout)["runs"][0]["samples"] == 1001


def test_report_has_the_runs_detections_and_they_equal_simulates(recorded):
    """The controller's detections, read back from the bag's /controller/diagnostics, are simulate's."""
    out, _ = recorded
    run = read_run(out / "aftc_stsmc" / "bag")
    sim = simulate(Scenario.paper("aftc_stsmc", duration=DURATION, **{"fault.onset": ONSET}))
    assert sim.detections, "the paper's fault is detected"
    keys = ("joint", "t", "source")
    assert [{k: d[k] for k in keys} for d in run.detections] == [{k: d[k] for k in keys} for d in sim.detections]
    report = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "report", str(out / "aftc_stsmc" / "bag"), "--json"],
                            capture_output=True, text=True, timeout=120)
    assert report.returncode == 0, report.stderr
    assert json.loads(report.stdout)["runs"][0]["detections"] == [{k: d[k] for k in keys} for d in sim.detections]


def test_play_waits_for_a_subscriber_that_is_behind_and_drops_nothing(monkeypatch):
    """A reliable keep-all subscriber behind: the middleware refuses the write ("cannot publish data") and
    play writes the same message again until it goes; a stop ends the wait; refusals for STALL_S are an error."""
    from rclpy._rclpy_pybind11 import RCLError

    from ftc_ros.cli import play
    from ftc_ros.run.signals import StopFlag

    class Pub:
        def __init__(self, refusals):
            self.refusals, self.sent = refusals, []

        def publish(self, data):
            if self.refusals:
                self.refusals -= 1
                raise RCLError("Failed to publish: cannot publish data, at rmw_publish.cpp:116")
            self.sent.append(data)
    pub = Pub(3)
    assert play._publish(pub, b"m", StopFlag(), "/joint_states") and pub.sent == [b"m"]
    stopped = StopFlag()
    stopped.set()
    assert not play._publish(Pub(1), b"m", stopped, "/joint_states")
    monkeypatch.setattr(play, "STALL_S", 0.05)
    with pytest.raises(OSError, match="took no message for 0.05 s"):
        play._publish(Pub(10 ** 9), b"m", StopFlag(), "/joint_states")

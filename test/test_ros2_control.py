"""The controller on a ros2_control robot: joint states by name in any order (extra joints ignored,
a state lacking one refused and counted), commands as std_msgs/Float64MultiArray in the order of
``joints``, and the whole graph in ros2_control's shape (realtime)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from ftc_ros.laws import make_law
from ftc_ros.nodes.common import to_stamp
from ftc_ros.params.schema import check_controller, check_plant, plant_defaults
from ftc_ros.rules import ParamError
from ftc_ros.run.controller_run import ControllerRun
from ftc_ros.run.scenario import Scenario
from ftc_ros.wire.messages import (
    CommandError,
    CommandInterface,
    Reference,
    command_from,
    command_from_array,
    order_by_name,
)

SIM = ("-p", "use_sim_time:=true")
NAMES = ["joint1", "joint2", "joint3"]
ORDER = ["joint3", "joint1", "joint2"]   # the effort controller's joints parameter, not the URDF's order
HARDWARE = ["joint2", "gripper_finger_joint", "joint3", "joint1"]   # joint_state_broadcaster's order


# ----- without ROS ---------------------------------------------------------------------------------
def test_joint_states_are_taken_by_name_extra_joints_ignored():
    values = [2.0, 9.0, 3.0, 1.0]
    assert order_by_name(HARDWARE, values, NAMES).tolist() == [1.0, 2.0, 3.0]
    assert order_by_name(["joint1", "joint3"], [1.0, 3.0], NAMES) is None   # joint2 missing
    assert order_by_name(HARDWARE, values[:3], NAMES) is None               # values do not pair with names
    assert command_from(5, HARDWARE, values, NAMES).tau.tolist() == [1.0, 2.0, 3.0]


def test_ros2_control_commands_follow_the_joints_parameter():
    iface = CommandInterface.of("ros2_control", "", ORDER, NAMES)
    assert iface.topic == "/effort_controller/commands" and iface.joints == tuple(ORDER)
    tau = np.array([10.0, 20.0, 30.0])   # model order
    assert iface.array(tau) == [30.0, 10.0, 20.0]
    assert command_from_array(iface.array(tau), iface.joints, NAMES).tau.tolist() == tau.tolist()
    assert CommandInterface.of("joint_state", "", [""], NAMES).joints == tuple(NAMES)   # default: the model's
    assert CommandInterface.of("joint_state", "", [""], NAMES).topic == "/joint_commands"
    for bad in (["joint1", "joint2"], ["joint1", "joint1", "joint3"], ["joint1", "joint2", "finger"]):
        with pytest.raises(ValueError, match="joints must be the robot's controlled joints"):
            CommandInterface.of("ros2_control", "", bad, NAMES)
    for data in ([1.0, 2.0], [1.0, float("nan"), 2.0]):
        with pytest.raises(CommandError):
            command_from_array(data, ORDER, NAMES)


def test_the_plant_takes_ros2_control_commands_only_in_realtime():
    flat = {**plant_defaults(), "command_interface": "ros2_control"}
    with pytest.raises(ParamError, match="joint_state when mode is lockstep"):
        check_plant(flat, NAMES)
    check_plant({**flat, "mode": "realtime", "joints": ORDER}, NAMES)
    with pytest.raises(ValueError, match="joints must be"):
        check_controller({**Scenario.paper("ftsmc").params, "control_law": "ftsmc", "joints": ["joint1"]}, 3,
                         joint_names=NAMES)


# ----- a ros2_control robot, played by this test ---------------------------------------------------
def expected_commands(states, law="ftsmc"):
    """The core's commands for the same states (ControllerRun, exact reference samples), in model order."""
    sc = Scenario.paper(law)
    run = ControllerRun(NAMES, {**sc.params, "control_law": law},
                        lambda name, p: make_law(name, sc.model, p, sc.control_period))
    out = []
    for stamp, q, qd in states:
        qr, qdr, qddr = sc.trajectory.samples(np.array([stamp / 1e9]))
        out.append(run.update(stamp, q, qd, Reference(qr[0], qdr[0], qddr[0])).tau)
    return out


def hardware_state(stamp: int, q: np.ndarray, qd: np.ndarray, names=HARDWARE) -> JointState:
    """A state as joint_state_broadcaster publishes it: the hardware's order, a gripper among the joints."""
    by_name = {"gripper_finger_joint": (0.04, 0.0), **{n: (q[i], qd[i]) for i, n in enumerate(NAMES)}}
    msg = JointState(name=list(names), position=[float(by_name[n][0]) for n in names],
                     velocity=[float(by_name[n][1]) for n in names], effort=[0.0] * len(names))
    msg.header.stamp = to_stamp(stamp)
    return msg


def test_the_controller_drives_a_ros2_control_robot_with_shuffled_joints(graph):
    commands = graph.watch("/effort_controller/commands", Float64MultiArray)
    diagnostics = graph.watch("/controller/diagnostics", DiagnosticArray)
    clock, states_pub = graph.publisher("/clock", Clock), graph.publisher("/joint_states", JointState)
    graph.start("trajectory_node", *SIM)
    graph.start("controller_node", *SIM, "-p", "control_law:=ftsmc", "-p", "command_interface:=ros2_control",
                "-p", f"joints:=[{', '.join(ORDER)}]")
    graph.wait_for(lambda: graph.node.count_subscribers("/joint_states") >= 1
                   and graph.node.count_publishers("/effort_controller/commands") >= 1, 60, "the controller")
    sc = Scenario.paper("ftsmc")
    sent = []
    for k in range(30):
        stamp = k * 1_000_000
        q = sc.q0 + 1e-3 * np.sin(np.arange(3) + k / 5.0)
        qd = 1e-2 * np.cos(np.arange(3) + k / 7.0)
        clock.publish(Clock(clock=to_stamp(stamp)))
        if k == 10:   # a state that lacks joint2: no command, counted on /controller/diagnostics
            states_pub.publish(hardware_state(stamp, q, qd, ["joint3", "gripper_finger_joint", "joint1"]))
            graph.wait_for(lambda: any(s.name == "controller: joint states" for m in diagnostics for s in m.status),
                           30, "the refused state on /controller/diagnostics")
            continue
        states_pub.publish(hardware_state(stamp, q, qd))
        sent.append((stamp, q, qd))
        graph.wait_for(lambda: len(commands) >= len(sent), 30, f"the command for state {k}")
    status = next(s for m in diagnostics for s in m.status if s.name == "controller: joint states")
    values = {kv.key: kv.value for kv in status.values}
    assert values["refused"] == "1" and "lacks joints ['joint2']" in values["last_problem"]
    assert len(commands) == len(sent)   # one command per usable state, none for the refused one
    perm = [NAMES.index(j) for j in ORDER]
    for got, tau in zip(commands, expected_commands(sent)):
        assert list(got.data) == tau[perm].tolist()   # bit for bit the core's torque, in the joints' order


def test_the_whole_graph_runs_in_ros2_control_shape_realtime(graph, tmp_path):
    commands = graph.watch("/effort_controller/commands", Float64MultiArray)
    iface = ("-p", "command_interface:=ros2_control", "-p", f"joints:=[{', '.join(ORDER)}]")
    summary = tmp_path / "summary.json"
    graph.start_loop("ftsmc", plant=("-p", "mode:=realtime", "-p", f"summary_file:={summary}", *iface),
                     controller=iface, duration=1.0)
    plant = graph.procs["plant_node#0"]
    graph.wait_for(lambda: plant.poll() is not None, 120, "the realtime plant to finish its 1 s run")
    assert plant.returncode == 0, graph.logs()
    run = json.loads(summary.read_text())
    assert run["refused"] == 0 and run["answered_in_period"] + run["unstamped_repeat"] > 0, run
    assert run["machine"]["verdict"] in ("feasible", "marginal", "not feasible") and "on_time_vs_ceiling" in run
    assert "realtime period is" in graph.logs()   # the one line before the run
    # what the observer caught of the commands (it may join late on a busy machine): the interface's shape
    assert all(len(c.data) == 3 and np.all(np.isfinite(c.data)) for c in commands)


def test_the_shipped_ros2_control_files_name_the_urdf_joints():
    """config/ros2_controllers.yaml and the URDF's <ros2_control> block: what a user copies onto their arm."""
    import xml.etree.ElementTree as ET

    import yaml

    from ftc_ros.arm.resources import default_urdf, share_dir
    config = yaml.safe_load((share_dir() / "config" / "ros2_controllers.yaml").read_text())
    manager = config["controller_manager"]["ros__parameters"]
    assert manager["update_rate"] == 1000
    assert manager["joint_state_broadcaster"]["type"] == "joint_state_broadcaster/JointStateBroadcaster"
    assert manager["effort_controller"]["type"] == "effort_controllers/JointGroupEffortController"
    assert config["effort_controller"]["ros__parameters"]["joints"] == NAMES
    block = ET.parse(default_urdf()).getroot().find("ros2_control")
    assert block.find("hardware/plugin").text == "mock_components/GenericSystem"
    joints = block.findall("joint")
    assert [j.get("name") for j in joints] == NAMES
    for j in joints:
        assert [c.get("name") for c in j.findall("command_interface")] == ["effort"]
        assert [s.get("name") for s in j.findall("state_interface")] == ["position", "velocity", "effort"]

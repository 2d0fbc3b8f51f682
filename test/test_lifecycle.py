"""/controller as a managed node: its lifecycle through the standard lifecycle_msgs services (what
``ros2 lifecycle`` calls), on a real graph with a running plant; ``ftc-ros lifecycle`` speaks them too."""

import subprocess
import sys

from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from sensor_msgs.msg import JointState

from ftc_ros.nodes.common import from_stamp

SIM = ("-p", "use_sim_time:=true")


def lifecycle(graph, *args):
    """``ftc-ros lifecycle ...`` in its own process, as a user runs it."""
    return subprocess.run([sys.executable, "-m", "ftc_ros.cli", "lifecycle", *args, "--timeout", "60"],
                          env=graph.env, capture_output=True, text=True, timeout=180)


def call(graph, srv_type, name: str, request):
    with graph.lock:
        client = graph.node.create_client(srv_type, f"/controller/{name}")
    assert client.wait_for_service(timeout_sec=60), f"/controller/{name} not found"
    return graph._answer(client.call_async(request), name)


def state(graph) -> str:
    return call(graph, GetState, "get_state", GetState.Request()).current_state.label


def transition(graph, tid: int) -> bool:
    return call(graph, ChangeState, "change_state", ChangeState.Request(transition=Transition(id=tid))).success


def test_a_controller_started_unconfigured_commands_only_once_activated_and_stops_at_deactivate(graph):
    commands = graph.watch("/joint_commands", JointState)
    states = graph.watch("/joint_states", JointState)
    graph.start("trajectory_node", *SIM)
    graph.start("controller_node", *SIM, "-p", "control_law:=ftsmc", "-p", "autostart:=false")
    assert lifecycle(graph, "get", "/controller").stdout.strip() == "unconfigured [1]"
    plant = graph.start("plant_node", "-p", "duration:=0.0", "-p", "mode:=realtime")
    graph.wait_for(lambda: len(states) > 10, 60, "the plant's first states")   # re-sent while no command comes
    assert commands == []   # unconfigured: nothing sent while the plant waits

    res = lifecycle(graph, "set", "/controller", "activate")   # not available from unconfigured
    assert res.returncode == 1 and "Unknown transition requested" in res.stdout and "configure" in res.stdout
    res = lifecycle(graph, "set", "/controller", "configure")
    assert res.returncode == 0 and res.stdout.strip() == "Transitioning successful", res
    assert state(graph) == "inactive"
    seen = len(states)
    graph.wait_for(lambda: len(states) > seen + 10, 60, "more states")
    assert commands == []   # inactive: still nothing

    listed = lifecycle(graph, "list", "/controller").stdout
    assert "- activate [3]" in listed and "- cleanup [2]" in listed
    assert transition(graph, Transition.TRANSITION_ACTIVATE) and state(graph) == "active"
    graph.wait_for(lambda: len(commands) > 100, 60, "commands once active")

    assert transition(graph, Transition.TRANSITION_DEACTIVATE)

    def newest(box) -> int:
        return max(from_stamp(m.header.stamp) for m in list(box))
    # none after the answers in flight: the plant's time runs 0.3 s past the newest command (a command answers
    # a state and carries its stamp, so commands still going out would keep up with the states; counts of this
    # test's views would not tell, as they lag under load)
    graph.wait_for(lambda: newest(states) > newest(commands) + 300_000_000, 60, "0.3 s of states with no command")
    assert transition(graph, Transition.TRANSITION_CLEANUP) and state(graph) == "unconfigured"
    assert plant.poll() is None


def test_a_refused_configure_leaves_the_controller_unconfigured_with_the_reason(graph):
    ctrl = graph.start("controller_node", *SIM, "-p", "autostart:=false", "-p",
                       "robot_description_file:=/nonexistent/arm.urdf")
    res = lifecycle(graph, "set", "/controller", "configure")
    assert res.returncode == 1 and res.stdout.strip() == "Transitioning failed", res
    assert state(graph) == "unconfigured"
    assert ctrl.poll() is None   # still there, to be configured again
    graph.wait_for(lambda: "configure refused" in open(ctrl.log_path).read(), 30, "the reason in the log")
    assert "robot_description_file" in open(ctrl.log_path).read()

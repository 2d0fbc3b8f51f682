"""Nothing breaks it: bad start-up configurations, floods, intruders, dying peers, killed recorders,
full disks, bad files and Ctrl-C, each on real node processes."""

from __future__ import annotations

import json
import math
import os
import re
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph import from_a_terminal, left_behind, marked_env, marked_processes
from sensor_msgs.msg import JointState

from ftc_ros.arm.resources import share_dir
from ftc_ros.bag.reader import BagError, check_bag, read_run
from ftc_ros.nodes import NODES as NODE_MODULES
from ftc_ros.nodes.common import from_stamp

SIM = ("-p", "use_sim_time:=true")
NAMES = ["joint1", "joint2", "joint3"]


def status_values(arr: DiagnosticArray) -> dict:
    return {f"{s.name}/{kv.key}": kv.value for s in arr.status for kv in s.values}


def run_values(status: list) -> dict:
    return status_values(status[-1]) if status else {}


def cli(*args, env=None, timeout=120):
    return subprocess.run([sys.executable, "-m", "ftc_ros.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def start_loop(graph, law="ftsmc", *plant_args):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    ctrl, plant = graph.start_loop(law, plant=tuple(plant_args), observers=1, duration=0.0)
    graph.wait_for(lambda: len(states) > 300, 60, "the loop to run")
    return states, status, ctrl, plant


# ----- start-up ---------------------------------------------------------------------------------
BAD_STARTS = [
    ("plant_node", ["-p", "mode:=bogus"], "mode"),
    ("controller_node", ["-p", "control_law:=pid"], "valid laws"),
    ("plant_node", ["-p", "robot_description_file:=/nonexistent/arm.urdf"], "robot_description_file"),
    ("controller_node", ["-p", "robot_description_file:=/nonexistent/arm.urdf"], "robot_description_file"),
    ("trajectory_node", ["-p", "robot_description_file:=/nonexistent/arm.urdf"], "robot_description_file"),
    ("controller_node", ["-p", "switch_blend_time:=-1.0"], "switch_blend_time"),
    ("plant_node", ["-p", "duration:=-5.0"], "duration"),
    ("plant_node", ["-p", "command_timeout:=-1.0"], "command_timeout"),
    ("plant_node", ["-p", "republish_period:=0.0"], "republish_period"),
    ("plant_node", ["-p", "duration:=abc"], "duration"),
    ("controller_node", ["-p", "pftc_stsmc.k:=[-1.0]"], "pftc_stsmc.k"),          # an inactive law's gain
    ("plant_node", ["-p", "fault.rho.offset:=1.5"], "fault.rho"),
    ("plant_node", ["-p", "uncertainty.coulomb:=[1.0, 2.0]"], "uncertainty.coulomb"),
    ("trajectory_node", ["-p", "horizon:=0.0"], "horizon"),
    ("recorder_node", ["-p", "topics:=[/nonsense]"], "topics"),
    ("plant_node", ["--params-file", "/nonexistent/params.yaml"], "params file"),
]


def test_every_bad_start_up_configuration_exits_2_and_names_what_is_wrong(graph, tmp_path):
    malformed = tmp_path / "malformed.yaml"
    malformed.write_text("/**:\n  ros__parameters:\n    duration: [1.0\n")
    mistyped = tmp_path / "mistyped.yaml"
    mistyped.write_text("/**:\n  ros__parameters:\n    duration: twenty\n")
    cases = BAD_STARTS + [("plant_node", ["--params-file", str(malformed)], "params file"),
                          ("plant_node", ["--params-file", str(mistyped)], "duration")]
    procs = [(n, a, w, subprocess.Popen([sys.executable, "-m", NODE_MODULES[n], "--ros-args", *a], env=graph.env,
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
             for n, a, w in cases]
    failures = []
    for name, args, word, p in procs:
        out, _ = p.communicate(timeout=60)
        last = out.strip().splitlines()[-1] if out.strip() else ""
        if p.returncode != 2 or word not in last or "Traceback" in out:
            failures.append(f"{name} {args}: rc={p.returncode}: {out[-400:]}")
    assert not failures, "\n".join(failures)


# ----- floods and intruders ---------------------------------------------------------------------
def test_a_command_flood_never_wedges_the_lockstep_loop(graph):
    """5,000 non-finite commands for the latest state, as fast as a Python thread sends them: all refused,
    and once the flooding publisher has left, the loop goes on (a condition with a deadline)."""
    states, status, _, _ = start_loop(graph, "ftsmc")
    flood = graph.publisher("/joint_commands", JointState)
    nan = JointState(name=NAMES, effort=[math.nan] * 3)
    for _ in range(5000):
        nan.header.stamp = states[-1].header.stamp   # the latest state's own stamp, as in the report
        flood.publish(nan)
    # a burst lands in the plant's 64-deep command queue: what reached it is refused and counted
    graph.wait_for(lambda: int(run_values(status).get("plant: run/refused_commands", 0)) >= 20, 60,
                   "refusals counted")
    graph.drop_publisher(flood)
    n_at_end = from_stamp(states[-1].header.stamp)
    graph.wait_for(lambda: from_stamp(states[-1].header.stamp) > n_at_end + 100_000_000, 60, "steps after the flood")


def test_a_second_publisher_of_commands_stops_the_arm_and_never_steers_it(graph):
    """A stranger copying the controller's frame_id, answering each state with [900, -900, 900] Nm: while it
    is matched no command is applied (time stands still, the arm is held); once it leaves the loop resumes."""
    states, status, ctrl, _ = start_loop(graph, "nn_stsmc")
    evil = graph.publisher("/joint_commands", JointState)
    graph.wait_for(lambda: any("no command applied until one remains" in a.status[1].message
                               and "(/controller, /test_observer)" in a.status[1].message for a in list(status)),
                   30, "/fault_status saying who is there")
    frozen = from_stamp(states[-1].header.stamp)
    frame = f"/controller#{ctrl.pid}"
    for _ in range(200):
        msg = JointState(name=NAMES, effort=[900.0, -900.0, 900.0])
        msg.header.stamp, msg.header.frame_id = states[-1].header.stamp, frame
        evil.publish(msg)
    graph.wait_for(lambda: int(run_values(status).get("plant: run/contested_commands", 0)) >= 50, 30,
                   "the stranger's commands counted, not applied")
    assert max(from_stamp(m.header.stamp) for m in list(states)) <= frozen + 50_000_000   # a lease's worth at most
    assert all(abs(e) < 500 for m in list(states) for e in m.effort)   # 900 Nm never delivered
    graph.drop_publisher(evil)
    graph.wait_for(lambda: from_stamp(states[-1].header.stamp) > frozen + 1_000_000_000, 60, "the loop resumed")
    q = np.array([m.position for m in list(states)])
    assert np.all(np.abs(q) < 2.0), np.abs(q).max()   # the reference stays within 1 rad


def test_an_absurd_command_holds_the_arm_in_a_sane_range(graph):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    graph.start("plant_node", "-p", "duration:=0.0")
    pub = graph.publisher("/joint_commands", JointState)
    graph.wait_for(lambda: states, 30, "the first state")
    for _ in range(5):   # finite, but it would throw the arm around at thousands of rad/s
        cmd = JointState(name=NAMES, effort=[1e7, -1e7, 1e7])
        cmd.header.stamp = states[-1].header.stamp
        pub.publish(cmd)
        n = len(states)
        graph.wait_for(lambda n=n: len(states) > n, 10, "the next state")
    graph.wait_for(lambda: "sane range" in status[-1].status[1].message or "velocity" in status[-1].status[1].message,
                   10, "a brake report")
    graph.wait_for(lambda: int(run_values(status)["plant: run/brake_steps"]) >= 5, 5, "every brake step counted")
    assert all(np.all(np.abs(m.position) < 1e-9) and np.all(np.array(m.velocity) == 0.0) for m in states)


def test_realtime_counts_stale_and_future_stamps_and_applies_neither(graph):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    graph.start("plant_node", "-p", "mode:=realtime", "-p", "duration:=0.0", "-p", "fault.enabled:=false")
    pub = graph.publisher("/joint_commands", JointState)
    graph.wait_for(lambda: states, 30, "the first state")
    start = JointState(name=NAMES, effort=[0.0, 0.0, 0.0])   # answers state 0: the run starts, then brakes
    start.header.stamp = states[0].header.stamp
    pub.publish(start)
    graph.wait_for(lambda: run_values(status).get("plant: run/brake") == "true"
                   and "no command" in status[-1].status[1].message, 10, "the brake after the timeout")
    n = len(states)
    for sec, nanosec in [(0, 5), (1_000_000_000, 0)] * 20:   # older than the state (never sent), far ahead
        cmd = JointState(name=NAMES, effort=[50.0, 50.0, 50.0])
        cmd.header.stamp.sec, cmd.header.stamp.nanosec = sec, nanosec
        pub.publish(cmd)
        time.sleep(0.005)
    graph.wait_for(lambda: int(run_values(status).get("plant: run/stale_commands", 0)) >= 20
                   and int(run_values(status).get("plant: run/future_commands", 0)) >= 20, 10, "stamps counted")
    assert all(abs(e) < 1.0 for m in states[n:] for e in m.effort)   # none of them was applied


# ----- dying peers ------------------------------------------------------------------------------
def test_a_held_plant_reports_on_a_wall_clock_rate_to_a_late_monitor(graph):
    states, status, ctrl, _ = start_loop(graph, "ftsmc")
    ctrl.kill()
    ctrl.wait()
    graph.wait_for(lambda: run_values(status).get("plant: run/brake") == "true", 60, "brake")
    late = graph.watch("/fault_status", DiagnosticArray)   # a monitor that joins during the hold
    graph.wait_for(lambda: len(late) >= 3, 60, "reports to a monitor that joined during the hold")
    # sim time stands still while held: these reports come on the wall clock, not on sim time
    assert len({from_stamp(m.header.stamp) for m in late[-2:]}) == 1
    assert "no command for the state" in status[-1].status[1].message


def test_experiment_names_a_killed_node_and_leaves_no_process(tmp_path):
    env, marker = marked_env()
    proc = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "experiment", "--out", str(tmp_path), "--laws",
                             "ftsmc", "--duration", "30"], env=env,
                            stderr=subprocess.PIPE, text=True)
    summary = tmp_path / "ftsmc" / "plant_summary.json"
    deadline = time.monotonic() + 90
    while not (summary.exists() and json.loads(summary.read_text() or "{}").get("time", 0) > 0.5):
        assert time.monotonic() < deadline and proc.poll() is None, "the run did not start"
        time.sleep(0.2)
    controllers = marked_processes(marker, "controller_node")
    assert controllers
    os.kill(controllers[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "controller_node" in err and "died" in err and "controller.log" in err
    assert left_behind(marker) == []


# ----- bags -------------------------------------------------------------------------------------
def test_a_killed_recorder_loses_at_most_a_second_and_reindex_makes_the_bag_whole(graph, tmp_path):
    """What a SIGKILL costs, in sim time: the loop is paced at most at wall speed (max_real_time_factor 1)
    and gated by the recorder (recorder_lead periods), so the unflushed tail is at most flush_period
    (0.5 s) + recorder_lead (0.2 s) of sim time whatever the load; a busy machine only slows sim time."""
    bag = tmp_path / "bag"
    rec = graph.start("recorder_node", "-p", f"output:={bag}")
    states = graph.watch("/joint_states", JointState)
    graph.start_loop("ftsmc", observers=2, duration=0.0, plant=("-p", "max_real_time_factor:=1.0"))
    graph.wait_for(lambda: len(states) > 1500, 60, "the recorded loop to run")
    # the recorder writes each node's parameters into the bag as soon as it has fetched them (the law's
    # name among them); under load that fetch can take longer than 1500 states: wait for it, as a user
    # would see it in the log, so that the kill tests what a killed recording keeps
    graph.wait_for(lambda: "stored the parameters of /controller" in Path(rec.log_path).read_text(), 60,
                   "the recorder to store /controller's parameters")
    rec.send_signal(signal.SIGKILL)
    rec.wait()
    seen = from_stamp(states[-1].header.stamp)   # the newest state on the graph once the recorder is dead
    with pytest.raises(BagError, match="ftc-ros reindex"):
        check_bag(bag)
    report = cli("report", str(bag), env=graph.env)
    assert report.returncode == 2 and "ftc-ros reindex" in report.stderr and "Traceback" not in report.stderr
    done = cli("reindex", str(bag), env=graph.env)
    assert done.returncode == 0, done.stderr
    assert (bag / "metadata.yaml").is_file()
    run = read_run(bag)   # Table 2 from the rescued bag
    assert run.samples > 1000 and run.law == "ftsmc"
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(next(bag.glob("*.mcap")), "rb") as f:
        kept = make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(topics=["/joint_states"])
        last = max(from_stamp(msg.header.stamp) for _, _, _, msg in kept)
    assert seen - last < 1_000_000_000, f"{(seen - last) / 1e9:.3f} s of sim time lost"
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        assert sum(1 for _ in reader.messages()) > 1000


def test_a_full_disk_stops_the_recorder_with_an_error_and_keeps_what_it_wrote(graph, tmp_path):
    bag = tmp_path / "bag"
    limit = 400_000   # bytes a file may grow to (RLIMIT_FSIZE): a disk that fills up mid-run
    log = tmp_path / "rec.log"
    ready = tmp_path / "recorder.ready"   # as the experiment does: the plant starts once the recorder has
    with open(log, "w") as out:           # matched the controller and the trajectory (a busy machine's discovery
        rec = subprocess.Popen([sys.executable, "-m", NODE_MODULES["recorder_node"], "--ros-args", "-p",
                                f"output:={bag}", "-p", f"ready_file:={ready}", "-p",   # must not put /reference
                                "ready_topics:=[/joint_commands, /reference]"],        # after the full disk)
                               env=graph.env, stdout=out, stderr=subprocess.STDOUT,
                               preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit)))
    states = graph.watch("/joint_states", JointState)
    graph.start("trajectory_node", "-p", "use_sim_time:=true")
    graph.start("controller_node", "-p", "use_sim_time:=true", "-p", "control_law:=ftsmc")
    graph.wait_for(ready.exists, 60, "the recorder to see the controller and the trajectory")
    plant = graph.start("plant_node", "-p", "duration:=0.0", "-p", "wait_for_subscribers:=3")   # + this test, + rec
    assert rec.wait(timeout=60) == 1
    text = log.read_text()
    assert "cannot write" in text and "Traceback" not in text
    assert plant.poll() is None                     # the rest of the graph keeps running
    n = len(states)
    graph.wait_for(lambda: len(states) > n + 200, 10, "the loop after the recorder died")
    said = re.search(r"(\d+) of the (\d+) messages it was given are on disk", text)
    assert said, text[-2000:]
    res = cli("reindex", str(bag), env=graph.env)
    assert res.returncode == 0 and int(said.group(1)) == int(re.search(r": (\d+) messages on", res.stdout).group(1))
    assert read_run(bag).samples > 100
    assert cli("report", str(bag), env=graph.env).returncode == 0   # a run until stopped: no end to fall short of


@pytest.mark.parametrize("content", [b"", b"garbage, not a bag at all", b"\x89MCAP0\r\n\x01\x02\x03"])
def test_report_and_play_on_a_bad_file_say_one_line_and_exit_2(tmp_path, content):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(content)
    for args in (["report", str(bad)], ["play", str(bad)]):
        res = cli(*args)
        lines = [line for line in res.stderr.splitlines() if line.strip()]
        assert res.returncode == 2 and len(lines) == 1 and "bad.mcap" in lines[0], (args, res.stderr)


# ----- clean exits ------------------------------------------------------------------------------
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_every_node_stops_cleanly_on_a_signal(graph, tmp_path, sig):
    rec = graph.start("recorder_node", "-p", f"output:={tmp_path / 'bag'}")
    states, _, ctrl, plant = start_loop(graph, "nn_stsmc", "-p", "wait_for_subscribers:=3")
    for proc in list(graph.procs.values()):
        proc.send_signal(sig)
    for name, proc in list(graph.procs.items()):
        assert proc.wait(timeout=30) == 0, name
        text = Path(proc.log_path).read_text()
        assert "Traceback" not in text and "FATAL" not in text, (name, text[-2000:])
    assert rec.returncode == 0 and (tmp_path / "bag" / "metadata.yaml").is_file()


def test_play_loop_stops_cleanly_on_ctrl_c(graph, tmp_path):
    from rclpy.serialization import serialize_message

    from ftc_ros.bag.writer import BagWriter
    writer = BagWriter(tmp_path / "bag")
    writer.add_topic("/joint_states", "sensor_msgs/msg/JointState", [{}])
    for k in range(200):
        writer.write("/joint_states", serialize_message(JointState(name=NAMES)), k * 10_000_000, k * 10_000_000)
    writer.close()
    seen = graph.watch("/joint_states", JointState)
    report = tmp_path / "report.yaml"
    proc = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "play", str(tmp_path / "bag"), "--loop",
                             "--rate", "10", "--report", str(report)], env=graph.env, stderr=subprocess.PIPE, text=True)
    graph.wait_for(lambda: len(seen) > 250, timeout=120, what="the player in its second pass")   # looping
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert "Traceback" not in err and proc.returncode == 0, err
    done = yaml.safe_load(report.read_text())   # stopped between two messages, the report written
    assert done["interrupted"] is True and done["sent"] >= 250


def start_experiment(out: Path, steps_before: int = 1000):
    """``ftc-ros experiment`` in the background, returned once its run has stepped ``steps_before`` times."""
    env, marker = marked_env({k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"})   # it reserves its own
    proc = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "experiment", "--laws", "ftsmc", "--duration", "60",
                             "--out", str(out)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=from_a_terminal)
    summary = out / "ftsmc" / "plant_summary.json"

    def steps() -> int:
        try:
            return int(json.loads(summary.read_text()).get("steps") or 0)
        except (OSError, ValueError):
            return 0
    deadline = time.monotonic() + 300
    while steps() < steps_before and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert proc.poll() is None and steps() >= steps_before, "the run did not start"
    return proc, marker


@pytest.mark.parametrize("sig, code, said", [(signal.SIGINT, 130, "interrupted"),
                                             (signal.SIGTERM, 143, "stopped by SIGTERM"),
                                             (signal.SIGHUP, 129, "stopped by SIGHUP")])
def test_a_signal_on_an_experiment_stops_it_as_ctrl_c_does(tmp_path, sig, code, said):
    """Ctrl-C, ``kill``/``timeout`` (SIGTERM) or a closed terminal (SIGHUP) during a run: one line, exit
    128 + n, the graph stopped in order (the recorder last, its bag finished: summary, index,
    metadata.yaml), no node process left behind."""
    out = tmp_path / "exp"
    proc, marker = start_experiment(out)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == code and err.rstrip().endswith(f"ftc-ros experiment: {said}"), err[-2000:]
    assert "Traceback" not in err
    bag = out / "ftsmc" / "bag"
    check_bag(bag)   # finished, not merely rescued
    assert (bag / "metadata.yaml").is_file() and read_run(bag).samples >= 1000
    assert left_behind(marker) == []   # no node process


def test_a_sigkilled_experiment_leaves_no_node_behind(tmp_path):
    """SIGKILL gives the command no chance to stop its graph: the nodes' parent-death signal does it, and
    the recorder still finishes its bag (a SIGTERM of its own)."""
    out = tmp_path / "exp"
    proc, marker = start_experiment(out)
    assert marked_processes(marker)
    proc.kill()
    proc.wait(timeout=30)
    assert left_behind(marker) == []
    check_bag(out / "ftsmc" / "bag")


# ----- command line -----------------------------------------------------------------------------
def test_command_line_refuses_bad_values_in_one_line(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    for args in (["experiment", "--duration", "-1"], ["experiment", "--out", str(a_file)],
                 ["simulate", "--duration", "-1"], ["simulate", "--duration", "0"],
                 ["sweep", "--law", "ftsmc", "--param", "ftsmc.k1", "--values", "[1,2"]):
        res = cli(*args, timeout=60)
        assert res.returncode == 2 and "Traceback" not in res.stderr and res.stderr.count("\n") <= 2, (args, res)


def test_json_is_strict_and_list_valued_sweeps_work():
    def strict(text):
        return json.loads(text, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    short = strict(cli("simulate", "--law", "ftsmc", "--duration", "0.5", "--json").stdout)   # ends before the fault
    assert short["runs"][0]["max_abs_error_after_fault"]["joint1"] is None
    res = cli("sweep", "--law", "ftsmc", "--param", "ftsmc.k1", "--values", "[80,80,110],[100,100,130]",
              "--duration", "0.3", "--json")
    assert res.returncode == 0, res.stderr
    assert [r["value"] for r in strict(res.stdout)["runs"]] == [[80, 80, 110], [100, 100, 130]]


def test_an_unavailable_subcommand_says_why():
    code = ("import sys; sys.modules['ftc_ros.cli.experiment'] = None\n"
            "from ftc_ros.cli import main; sys.exit(main(['experiment', '--laws', 'x']))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "needs a module that is not installed" in res.stderr, res.stderr


# ----- a loop that cannot keep up ---------------------------------------------------------------
def test_a_starved_realtime_loop_says_so_and_never_commands_a_runaway_torque(graph):
    commands = graph.watch("/joint_commands", JointState)
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    ctrl, plant = graph.start_loop("nn_stsmc", plant=("-p", "mode:=realtime"), observers=1, duration=0.0)
    graph.wait_for(lambda: len(states) > 500, 60, "the realtime loop to run")
    for _ in range(6):   # starve both on purpose: 120 ms stops of the controller, then of the plant
        for proc in (ctrl, plant):
            os.kill(proc.pid, signal.SIGSTOP)
            time.sleep(0.12)
            os.kill(proc.pid, signal.SIGCONT)
            time.sleep(0.3)
    graph.wait_for(lambda: "stepped late" in Path(plant.log_path).read_text(), 10, "a warning with the miss rate")
    values = run_values(status)
    assert float(values["plant: run/late_fraction"]) > 0 and float(values["plant: run/real_time_factor"]) < 1
    graph.wait_for(lambda: any("no command" in a.status[1].message for a in list(status)), 30,
                   "the brake's report of the controller's stops")   # this test's view of /fault_status lags
    efforts = np.array([m.effort for m in list(commands)])
    assert np.all(np.isfinite(efforts)) and np.abs(efforts).max() < 1e6
    assert np.all(np.abs(np.array([m.position for m in list(states)])) < 2.0)   # stayed on the reference


def test_the_controller_refuses_its_own_runaway_output_and_the_plant_holds(graph):
    states, status, ctrl, _ = start_loop(graph, "ftsmc")
    commands = graph.watch("/joint_commands", JointState)
    assert graph.set_params("/controller", max_effort=1.0)[0].successful   # far below what the law needs
    graph.wait_for(lambda: "not published" in Path(ctrl.log_path).read_text(), 60, "the refusal")
    graph.wait_for(lambda: run_values(status).get("plant: run/brake") == "true", 60, "the plant's brake")
    first = re.search(r"t=([0-9.]+) s: ftsmc computed", Path(ctrl.log_path).read_text())
    refused_ns = round(float(first.group(1)) * 1e9)
    held_at = from_stamp(states[-1].header.stamp)
    graph.wait_for(lambda: int(run_values(status).get("plant: run/steps", 0)) > 0, 60, "the run's figures")
    assert ctrl.poll() is None   # the controller is alive: it refuses, it did not die
    late = [m for m in list(commands) if from_stamp(m.header.stamp) >= refused_ns]
    assert all(np.abs(m.effort).max() <= 1.0 for m in late)   # nothing beyond max_effort went out after it
    assert held_at <= refused_ns + 1_000_000 * 10   # and the plant stopped there (its brake)


def test_a_killed_trajectory_holds_the_lockstep_plant_and_a_new_one_resumes_it(graph):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    traj = graph.start("trajectory_node", *SIM)
    graph.start("controller_node", *SIM, "-p", "control_law:=ftsmc")
    graph.start("plant_node", "-p", "duration:=0.0", "-p", "wait_for_subscribers:=2")
    graph.wait_for(lambda: len(states) > 300, 60, "the loop to run")
    traj.kill()
    traj.wait()
    graph.wait_for(lambda: run_values(status).get("plant: run/brake") == "true", 15, "the hold")
    held_at = from_stamp(states[-1].header.stamp)
    graph.start("trajectory_node", *SIM)
    graph.wait_for(lambda: from_stamp(states[-1].header.stamp) > held_at + 100_000_000, 30, "steps again")
    graph.wait_for(lambda: run_values(status).get("plant: run/brake") == "false", 10, "brake released")


# ----- wrong runs are loud ----------------------------------------------------------------------
def one_line_refusal(res, word: str) -> None:
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr[-2000:]
    assert res.stderr.strip().count("\n") == 0 and word in res.stderr, res.stderr


def test_a_run_that_diverged_exits_3_and_says_why_in_one_line():
    res = cli("simulate", "--law", "ftsmc", "--duration", "0.5", "--set", "ftsmc.k1=[1e300,1e300,1e300]", "--json")
    assert res.returncode == 3, res.stderr[-2000:]
    run = json.loads(res.stdout)["runs"][0]   # the JSON is still written, with the verdict
    assert run["diverged"] and "refused its own output" in run["diverged_reason"]
    assert res.stderr.strip().splitlines()[-1] == (
        "ftc-ros simulate: 1 of 1 runs diverged (ftsmc: the controller refused its own output (2 times))")
    locked = cli("simulate", "--law", "ftsmc", "--duration", "1", "--set", "fault.kind=locked",
                 "--set", "fault.onset=0.5")
    assert locked.returncode == 0, locked.stderr[-2000:]   # a locked joint is a fault the run survives


def test_an_event_past_the_end_of_the_run_is_refused_before_it(tmp_path):
    res = cli("simulate", "--law", "ftsmc", "--duration", "0.5", "--event", "99:/controller:control_law=aftc_stsmc")
    one_line_refusal(res, "would never happen")
    assert cli("simulate", "--law", "ftsmc", "--duration", "0.5",
               "--event", "0.499:/controller:control_law=aftc_stsmc").returncode == 0   # the last period's start


BAD_FILES = {
    "typo.yaml": ("/**:\n  ros__parameters:\n    fault:\n      onsett: 2.0\n", "did you mean fault.onset"),
    "node_typo.yaml": ("/plant:\n  ros__parameters:\n    nn_stsmc:\n      eta: 0.1\n", "not a parameter of /plant"),
    "laughs.yaml": ("a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n",
                    "aliases"),
    "broken.yaml": ("/**: [1, 2\n", "not valid YAML"),
    "wrong_type.yaml": ("/**:\n  ros__parameters:\n    fault:\n      onset: soon\n", "fault.onset"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_a_bad_parameter_file_is_one_line_and_exit_2(tmp_path, name):
    text, word = BAD_FILES[name]
    path = tmp_path / name
    path.write_text(text)
    one_line_refusal(cli("simulate", "--law", "ftsmc", "--duration", "0.1", "--params-file", str(path)), word)


def test_a_parameter_file_over_10_mb_is_refused_unread(tmp_path):
    big = tmp_path / "big.yaml"
    with big.open("w") as f:
        f.write("/**:\n  ros__parameters:\n")
        f.write("    # padding\n" * 1_000_000)
    one_line_refusal(cli("simulate", "--law", "ftsmc", "--duration", "0.1", "--params-file", str(big)), "too large")


def test_a_files_node_sections_apply_in_simulate_as_ros_applies_them(tmp_path):
    """/** first, the node's own section wins: the same run as --set of the node's value."""
    from ftc_ros.arm.resources import default_params_file
    path = tmp_path / "sections.yaml"
    path.write_text(default_params_file().read_text()
                    + "\nplant:\n  ros__parameters:\n    fault:\n      onset: 0.3\n")
    runs = [cli("simulate", "--law", "ftsmc", "--duration", "0.5", *extra, "--json")
            for extra in (["--params-file", str(path)], ["--set", "fault.onset=0.3"], [])]
    mse = [json.loads(r.stdout)["runs"][0]["mse"] for r in runs]
    assert mse[0] == mse[1] != mse[2]


def test_unparsable_values_and_unwritable_outputs_are_one_line_before_any_work(tmp_path):
    one_line_refusal(cli("param", "set", "/plant", "fault.onset", "[1,2"), "not valid YAML")
    one_line_refusal(cli("simulate", "--law", "ftsmc", "--set", "fault.onset=[1,2"), "not valid YAML")
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    for args in (["sweep", "--laws", "ftsmc", "--grid", "fault.onset=3,5", "--duration", "0.2"],
                 ["benchmark", "--suite", str(share_dir() / "benchmark" / "suite-v2"), "--laws", "ftsmc", "--draws",
                  "1", "--duration", "0.2"]):   # v2: a suite without a protocol takes --duration
        one_line_refusal(cli(*args, "--out", str(a_file)), "is a file")
        one_line_refusal(cli(*args, "--out", "/proc/ftc_ros/out"), "cannot write there")


def test_a_changed_study_into_the_same_out_is_refused_naming_what_differs(tmp_path):
    out = str(tmp_path / "study")
    base = ["sweep", "--laws", "ftsmc", "--duration", "0.2", "--out", out]
    assert cli(*base, "--grid", "fault.onset=0.05,0.1").returncode == 0
    assert cli(*base, "--grid", "fault.onset=0.05,0.1").returncode == 0          # the same study: a resume
    res = cli(*base, "--grid", "fault.onset=0.05,0.15")
    one_line_refusal(res, "holds another study (grid:")


@pytest.mark.parametrize("edit, word", [
    (lambda s: s.replace('<mass value="', '<mass value="-', 1), "must be a finite number >= 0"),
    (lambda s: re.sub(r'<mass value="[^"]*"', '<mass value="nan"', s, count=1), "must be a finite number >= 0"),
    (lambda s: re.sub(r"<inertia [^>]*/>", "", s, count=1), "has no <inertia>"),
    (lambda s: re.sub(r'ixx="[^"]*"', 'ixx="-5.0"', s, count=1), "not positive semi-definite"),
    (lambda s: re.sub(r"<limit [^>]*/>", "", s, count=1), "not a usable URDF"),
    (lambda s: s[: len(s) // 2], "not XML"),
])
def test_a_urdf_that_is_not_a_physical_arm_is_refused_in_one_line(tmp_path, edit, word):
    from ftc_ros.arm.resources import default_urdf
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(edit(default_urdf().read_text()))
    one_line_refusal(cli("simulate", "--law", "ftsmc", "--duration", "0.1", "--robot", str(urdf)), word)

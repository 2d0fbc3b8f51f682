"""The ROS 2 graph: real node processes on a real DDS graph (own ROS_DOMAIN_ID per test)."""

import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

from ftc_ros.nodes.common import from_stamp
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.series import mse
from ftc_ros.run.simulator import simulate

SIM = ("-p", "use_sim_time:=true")


def status_values(arr: DiagnosticArray) -> dict:
    return {f"{s.name}/{kv.key}": kv.value for s in arr.status for kv in s.values}


def reference_by_stamp(refs) -> dict:
    """q_d at each absolute stamp (ns) from /reference windows."""
    out = {}
    for msg in refs:
        base = from_stamp(msg.header.stamp)
        for p in msg.points:
            out[base + p.time_from_start.sec * 1_000_000_000 + p.time_from_start.nanosec] = list(p.positions)
    return out


def run_lockstep(graph, law: str, duration: float, *plant_args: str):
    states = graph.watch("/joint_states", JointState)
    graph.refs = graph.watch("/reference", JointTrajectory)
    graph.start("trajectory_node", *SIM)
    graph.wait_for(lambda: graph.refs, 30, "the first /reference window")   # before the loop can move on
    graph.start("controller_node", *SIM, "-p", f"control_law:={law}")
    plant = graph.start("plant_node", "-p", f"duration:={duration}", "-p", "wait_for_subscribers:=2", *plant_args)
    assert plant.wait(timeout=120) == 0, graph.logs()
    total = int(round(duration / 1e-3)) + 1
    graph.wait_for(lambda: len({from_stamp(m.header.stamp) for m in states}) >= total, 10, "all states")
    by_stamp = {from_stamp(m.header.stamp): m for m in states}
    return [by_stamp[k] for k in sorted(by_stamp)]


@pytest.mark.parametrize("law,engine", [("ftsmc", "pinocchio"), ("nn_stsmc", "pinocchio"), ("nn_stsmc", "mujoco")])
def test_lockstep_over_ros_equals_simulate(graph, law, engine):
    duration, onset = 1.5, 0.5   # the fault (Eq. 55 forms) moved to 0.5 s so that it acts within the run
    states = run_lockstep(graph, law, duration, "-p", f"fault.onset:={onset}", "-p", f"engine:={engine}")
    sim = simulate(Scenario.paper(law, duration=duration, **{"fault.onset": onset, "engine": engine}))
    assert len(states) == sim.samples == 1501
    q = np.array([m.position for m in states])
    assert np.array_equal(q, sim.q)  # bit-identical trajectory
    assert np.array_equal(np.array([m.velocity for m in states]), sim.qd)
    ref = reference_by_stamp(graph.refs)
    q_ref = np.array([ref[from_stamp(m.header.stamp)] for m in states])   # from /reference alone
    ours = mse(q_ref - q)
    assert np.allclose(ours, list(sim.metrics()["mse"].values()), rtol=1e-9, atol=0)


def test_switch_law_at_run_time_and_refuse_unknown(graph):
    states = graph.watch("/joint_states", JointState)
    weights = graph.watch("/controller/nn_weights", JointState)
    graph.start_loop("aftc_stsmc", controller=("-p", "signal_decimation:=1"), observers=1, duration=0.0)
    graph.wait_for(lambda: len(states) > 300, 60, "the loop to run")
    bad = graph.set_params("/controller", control_law="pid")[0]
    assert not bad.successful and "valid laws" in bad.reason and "nn_stsmc" in bad.reason
    assert graph.get_param("/controller", "control_law") == "aftc_stsmc"
    assert not weights
    ok = graph.set_params("/controller", control_law="nn_stsmc")[0]
    t_answer = from_stamp(states[-1].header.stamp)
    assert ok.successful
    graph.wait_for(lambda: len(weights) > 5, 20, "NN weights")
    first = from_stamp(weights[0].header.stamp)
    assert first <= t_answer + 1_000_000_000  # promptly after the accepted set (this observer may lag)
    assert all(v == 0.0 for v in weights[0].position)  # the new law starts reset
    # the arm did not jump: the velocity change per step after the switch stays as small as before it
    graph.wait_for(lambda: from_stamp(states[-1].header.stamp) > first + 200_000_000, 20, "0.2 s after")
    stamps = np.array([from_stamp(m.header.stamp) for m in states])
    qd = np.array([m.velocity for m in states])
    jolt = np.abs(np.diff(qd, axis=0)).max(axis=1)
    before = jolt[(stamps[1:] > first - 300_000_000) & (stamps[1:] < first)].max()
    after = jolt[(stamps[1:] >= first) & (stamps[1:] < first + 200_000_000)].max()
    assert after < 3 * before + 1e-3


def test_fault_injected_at_run_time(graph):
    states = graph.watch("/joint_states", JointState)
    commands = graph.watch("/joint_commands", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    graph.start_loop("nn_stsmc", plant=("-p", "fault.enabled:=false"), observers=1, duration=0.0)
    graph.wait_for(lambda: len(commands) > 200, 60, "the loop to run with commands observed")
    n_set = len(states)   # states before any fault parameter is touched
    refused = graph.set_params("/plant", fault__rho__form="constant", fault__rho__offset=1.2)
    assert refused[0].successful and not refused[1].successful and "lock-in-place" in refused[1].reason
    results = graph.set_params("/plant", fault__rho__offset=0.0, fault__bias__form="constant",
                               fault__bias__offset=30.0, fault__onset_mode="relative", fault__onset=0.0,
                               fault__joint="joint2", fault__enabled=True)
    assert all(r.successful for r in results), [r.reason for r in results]
    graph.wait_for(lambda: any("fault active on joint2" in s.message for a in status for s in a.status), 20,
                   "fault status")
    period = 1_000_000
    onset = min(float(status_values(a)["plant: actuator fault/onset"]) for a in list(status)
                if any("fault active on joint2" in s.message for s in a.status))

    def deltas_after_onset() -> list:   # by stamp: this observer may lag the plant by any amount
        cmd = {from_stamp(m.header.stamp): np.array(m.effort) for m in list(commands)}
        after = [m for m in list(states) if from_stamp(m.header.stamp) > round(onset * 1e9) + period]
        return [m.effort[1] - cmd[from_stamp(m.header.stamp) - period][1]
                for m in after if from_stamp(m.header.stamp) - period in cmd]
    graph.wait_for(lambda: len(deltas_after_onset()) > 100, 60, "100 states after the onset, with their commands")
    deltas = deltas_after_onset()
    cmd = {from_stamp(m.header.stamp): np.array(m.effort) for m in list(commands)}
    assert np.allclose(deltas, 30.0, atol=1e-9)   # effort = command + bias on joint 2
    before = [m.effort[1] - cmd[from_stamp(m.header.stamp) - period][1]
              for m in states[:n_set] if from_stamp(m.header.stamp) - period in cmd]
    assert len(before) > 20 and np.allclose(before, 0.0, atol=1e-12)   # no fault: effort = command
    active = [status_values(a) for a in status if any("active on" in s.message for s in a.status)]
    assert active[-1]["plant: actuator fault/joint"] == "joint2"
    assert float(active[-1]["plant: actuator fault/bias"]) == 30.0


def test_killed_controller_brakes_the_plant_and_restart_resumes(graph):
    states, newest = graph.watch("/joint_states", JointState), graph.watch_newest("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    ctrl, _ = graph.start_loop("aftc_stsmc", plant=("-p", "mode:=realtime", "-p", "command_timeout:=0.05"), observers=1,
                               duration=0.0)
    graph.wait_for(lambda: len(states) > 500, 60, "the realtime loop to run")
    killed_at = from_stamp(states[-1].header.stamp)
    ctrl.kill()
    ctrl.wait()

    def brake_reports():   # after the kill (a realtime hiccup may have braked briefly before it)
        return [a for a in list(status) if status_values(a).get("plant: run/brake") == "true"
                and "no command" in a.status[1].message and from_stamp(a.header.stamp) >= killed_at]
    graph.wait_for(brake_reports, 10, "brake report")
    first = from_stamp(brake_reports()[0].header.stamp)   # the brake stays on from the kill on: still on 0.3 s later
    graph.wait_for(lambda: from_stamp(brake_reports()[-1].header.stamp) >= first + 300_000_000, 30, "the brake held")
    braked_at = from_stamp(brake_reports()[-1].header.stamp)
    graph.wait_for(lambda: from_stamp(states[-1].header.stamp) > braked_at + 200_000_000, 10, "states while braked")
    held = [m for m in list(states) if braked_at < from_stamp(m.header.stamp) <= braked_at + 200_000_000]
    assert len(held) > 20 and all(v == 0.0 for m in held for v in m.velocity)  # held still
    # the killed controller stays matched until its DDS lease ends (Fast DDS: about 20 s); a controller
    # started meanwhile would be a second publisher, and would run against a held arm (its law winding
    # up): the replacement starts once the plant sees no publisher of commands
    graph.wait_for(lambda: status_values(status[-1]).get("plant: run/command_publishers") == "0", 90,
                   "the killed controller gone from DDS")
    restart = from_stamp(newest[-1].header.stamp)
    graph.start("controller_node", *SIM, "-p", "control_law:=aftc_stsmc")
    # judged on the newest state (this test's KEEP_ALL view of 1 kHz states lags far behind on a busy machine)
    graph.wait_for(lambda: from_stamp(newest[-1].header.stamp) > restart and any(v != 0.0 for v in newest[-1].velocity),
                   60, "the arm following the reference again")
    graph.wait_for(lambda: status_values(status[-1]).get("plant: run/brake") == "false", 30, "brake release")
    assert np.all(np.isfinite([v for m in states for v in m.position]))


def test_malformed_commands_are_refused_and_never_integrated(graph):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    plant = graph.start("plant_node", "-p", "duration:=0.0")
    pub = graph.publisher("/joint_commands", JointState)
    graph.wait_for(lambda: states, 30, "the first state")
    names = ["joint1", "joint2", "joint3"]
    bad = [JointState(name=names[:2], effort=[1.0, 2.0]),
           JointState(name=names, effort=[1.0, math.nan, 2.0]),
           JointState(name=["joint1", "joint2", "elbow"], effort=[1.0, 2.0, 3.0]),
           JointState(name=names, effort=[1.0, math.inf, 2.0])]
    for i, msg in enumerate(bad, start=1):   # one at a time: the plant keeps only the newest command
        msg.header.stamp = states[0].header.stamp
        pub.publish(msg)
        graph.wait_for(lambda i=i: any(status_values(a).get("plant: run/refused_commands") == str(i)
                                       for a in list(status)), 10, f"{i} refusals reported")
    assert {from_stamp(m.header.stamp) for m in states} == {0}   # never advanced
    assert all(m.position == states[0].position for m in states)
    good = JointState(name=names, effort=[0.0, 1.0, 2.0])
    good.header.stamp = states[0].header.stamp
    pub.publish(good)
    graph.wait_for(lambda: any(from_stamp(m.header.stamp) == 1_000_000 for m in states), 10, "one step")
    assert plant.poll() is None  # still running
    assert "refused /joint_commands" in open(plant.log_path).read()


def test_ftc_ros_param_speaks_like_ros2_param(graph):
    import subprocess
    import sys
    graph.start("plant_node", "-p", "duration:=0.0")

    def param(*args):
        return subprocess.run([sys.executable, "-m", "ftc_ros.cli", "param", *args], env=graph.env,
                              capture_output=True, text=True, timeout=60)
    got = param("get", "/plant", "mode")
    assert got.returncode == 0 and got.stdout.strip() == "String value is: lockstep", got.stderr
    listed = param("list", "/plant")
    assert "  fault.enabled" in listed.stdout.splitlines() and "  uncertainty.coulomb" in listed.stdout.splitlines()
    refused = param("set", "/plant", "fault.rho.offset", "1.5")
    assert refused.returncode == 1 and refused.stdout.startswith("Setting parameter failed:")
    assert "lock-in-place" in refused.stdout
    ok = param("set", "/plant", "fault.bias.amplitude", "40.0")
    assert ok.returncode == 0 and ok.stdout.strip() == "Set parameter successful"
    assert param("get", "/plant", "fault.bias.amplitude").stdout.strip() == "Double value is: 40.0"
    assert param("get", "/plant", "uncertainty.coulomb").stdout.strip() == "Double array value is: [0.2, 0.3, 0.32]"
    missing = param("get", "/nobody", "x", "--timeout", "1")
    assert missing.returncode == 1 and "not found" in missing.stderr


def test_a_diverging_command_brakes_instead_of_integrating_nan(graph):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    plant = graph.start("plant_node", "-p", "duration:=0.0")
    pub = graph.publisher("/joint_commands", JointState)
    graph.wait_for(lambda: states, 30, "the first state")
    huge = JointState(name=["joint1", "joint2", "joint3"], effort=[1e308, -1e308, 1e308])   # finite, but not for long
    huge.header.stamp = states[0].header.stamp
    pub.publish(huge)
    graph.wait_for(lambda: any("integration diverged" in a.status[1].message for a in status), 10, "divergence report")
    assert all(np.all(np.isfinite(m.position)) and np.all(np.isfinite(m.velocity)) for m in states)
    assert plant.poll() is None


def test_lockstep_plant_reports_a_dead_controller_and_resumes_with_a_new_one(graph):
    states = graph.watch("/joint_states", JointState)
    status = graph.watch("/fault_status", DiagnosticArray)
    ctrl, _ = graph.start_loop("ftsmc", observers=1, duration=0.0)
    graph.wait_for(lambda: len(states) > 300, 60, "the loop to run")
    ctrl.kill()
    ctrl.wait()
    graph.wait_for(lambda: any("controller gone" in a.status[1].message for a in list(status)), 10, "stall report")
    stalled_at = from_stamp(states[-1].header.stamp)
    graph.start("controller_node", *SIM, "-p", "control_law:=ftsmc")
    graph.wait_for(lambda: from_stamp(states[-1].header.stamp) > stalled_at + 100_000_000, 30, "resumed steps")
    graph.wait_for(lambda: status_values(status[-1]).get("plant: run/brake") == "false", 10, "brake released")

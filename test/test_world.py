"""More of the world: torque limits (the paper's scenario unchanged when they are off)."""

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState

from ftc_ros.params.files import load_params_file
from ftc_ros.params.objects import saturation_from_params
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

TX60L = [126.0, 47.0, 32.0]


def test_saturation_limits_the_delivered_torque_and_reports_time_and_peak():
    flat = {**load_params_file(), "control_law": "nn_stsmc", "duration": 7.0, "actuator.saturate": True,
            "actuator.effort_limits": TX60L}
    run = simulate(Scenario.from_params(flat))
    assert np.all(np.abs(run.tau_delivered) <= np.array(TX60L) + 1e-12)
    assert run.run["saturated_time_s"] > 0 and run.run["peak_demand_nm"][1] > 47.0
    assert run.run["effort_limits_nm"] == TX60L
    summary = run.summary("simulate")
    assert not summary["comparable_to_paper"] and any("actuator.saturate" in d for d in summary["paper_differences"])
    free = simulate(Scenario.from_params({**flat, "actuator.saturate": False}))
    assert "saturated_time_s" not in free.run and np.abs(free.tau_delivered[:, 1]).max() > 47.0


def test_effort_limits_default_to_the_urdf_and_bad_ones_are_refused():
    sc = Scenario.paper("ftsmc")
    assert saturation_from_params({"actuator.saturate": False}, sc.model) is None
    assert saturation_from_params({"actuator.saturate": True}, sc.model).tolist() == \
        np.asarray(sc.model.model.effortLimit).tolist()
    assert saturation_from_params({"actuator.saturate": True, "actuator.effort_limits": [0.0, 47.0, 0.0]},
                                  sc.model).tolist()[1] == 47.0
    with pytest.raises(ValueError, match="must be >= 0"):
        saturation_from_params({"actuator.saturate": True, "actuator.effort_limits": [-1.0]}, sc.model)
    with pytest.raises(ValueError, match="3 finite numbers"):
        saturation_from_params({"actuator.saturate": True, "actuator.effort_limits": [1.0, 2.0]}, sc.model)


def test_saturation_switched_on_at_run_time_shows_on_fault_status(graph):
    status = graph.watch("/fault_status", DiagnosticArray)
    states = graph.watch("/joint_states", JointState)
    graph.start_loop(None, plant=("-p", "fault.onset:=0.0"), duration=0.0)   # the default law
    graph.wait_for(lambda: len(states) > 100, 60, "the loop to run")
    bad = graph.set_params("/plant", actuator__effort_limits=[1.0, -2.0, 3.0])[0]
    assert not bad.successful and "actuator.effort_limits" in bad.reason
    assert all(r.successful for r in graph.set_params("/plant", actuator__effort_limits=[126, 20, 32],
                                                        actuator__saturate=True))
    n = len(states)
    graph.wait_for(lambda: len(states) > n + 500, 60, "more of the run")

    def saturated():
        for arr in list(status)[-20:]:
            for s in arr.status:
                values = {kv.key: kv.value for kv in s.values}
                if s.name == "plant: run" and float(values.get("saturated_time_s", 0)) > 0:
                    return values
        return None
    graph.wait_for(saturated, 30, "saturation on /fault_status")
    assert saturated()["effort_limits_nm"] == "126 20 32"
    late = [m for m in list(states)[n + 100:]]
    assert late and max(abs(m.effort[1]) for m in late) <= 20.0 + 1e-9


# ----- sensor faults and noise -------------------------------------------------------------------
def test_the_encoder_model_is_seeded_per_sample_and_does_what_it_says():
    from ftc_ros.arm.sensors import sensor_from_params
    names = ["joint1", "joint2", "joint3"]
    q, qd = np.array([0.1, 0.2, 0.3]), np.array([1.0, 2.0, 3.0])
    noisy = sensor_from_params({"sensor.enabled": True, "sensor.noise_sd": 1e-3, "sensor.seed": 5}, names)
    again = sensor_from_params({"sensor.enabled": True, "sensor.noise_sd": 1e-3, "sensor.seed": 5}, names)
    a, b = noisy.measure(7, 0.007, q, qd), again.measure(7, 0.007, q, qd)
    assert np.array_equal(a[0], b[0]) and not np.array_equal(a[0], q) and np.array_equal(a[1], qd)
    assert np.all(np.abs(a[0] - q) < 6e-3)
    stuck = sensor_from_params({"sensor.enabled": True, "sensor.joint": "joint2", "sensor.onset": 0.5,
                                "sensor.stuck": True, "sensor.bias": 0.01}, names)
    before = stuck.measure(0, 0.0, q, qd)
    assert np.array_equal(before[0], q)
    frozen = stuck.measure(1, 0.6, q, qd)
    later = stuck.measure(2, 0.7, q + 1.0, qd)
    assert later[0][1] == frozen[0][1] == q[1] + 0.01 and later[1][1] == 0.0 and later[0][0] == q[0] + 1.0
    lossy = sensor_from_params({"sensor.enabled": True, "sensor.dropout": 1.0}, names)
    first = lossy.measure(0, 0.0, q, qd)
    assert np.array_equal(lossy.measure(1, 0.001, q + 1.0, qd)[0], first[0])   # nothing new arrives


@pytest.mark.parametrize("name, value, words", [("sensor.dropout", 1.5, "probability"),
                                                ("sensor.noise_sd", -1.0, ">= 0"),
                                                ("sensor.joint", "elbow", "a joint of"),
                                                ("sensor.seed", -3, "integer >= 0")])
def test_a_bad_sensor_value_is_refused_even_while_switched_off(name, value, words):
    from ftc_ros.arm.sensors import sensor_from_params
    with pytest.raises(ValueError, match=words):
        sensor_from_params({"sensor.enabled": False, name: value}, ["joint1", "joint2", "joint3"])


def test_the_controller_sees_the_encoders_and_the_metrics_the_truth():
    flat = {**load_params_file(), "control_law": "nn_stsmc", "duration": 1.0, "sensor.enabled": True,
            "sensor.noise_sd": 1e-3, "sensor.seed": 1}
    noisy = simulate(Scenario.from_params(flat))
    clean = simulate(Scenario.from_params({**flat, "sensor.enabled": False}))
    assert noisy.q_measured is not None and not np.array_equal(noisy.q_measured, noisy.q)
    assert np.allclose(noisy.q_measured, noisy.q, atol=6e-3)
    assert not np.array_equal(noisy.q, clean.q)                          # the noise reached the loop
    assert noisy.metrics()["mse"]["joint1"] == pytest.approx(float(np.mean((noisy.q_ref - noisy.q)[:, 0] ** 2)))


def test_in_lockstep_the_noisy_graph_equals_simulate_and_the_truth_is_published(graph):
    states = graph.watch("/joint_states", JointState)
    truth = graph.watch("/plant/true_joint_states", JointState)
    args = ("-p", "sensor.enabled:=true", "-p", "sensor.noise_sd:=0.001", "-p", "sensor.seed:=3")
    _, plant = graph.start_loop("pftc_stsmc", plant=tuple(args), observers=1, duration=0.5)   # + observer
    assert plant.wait(timeout=120) == 0, graph.logs()
    stamp = lambda m: m.header.stamp.sec * 10**9 + m.header.stamp.nanosec  # noqa: E731
    graph.wait_for(lambda: len({stamp(m) for m in truth}) >= 501, 10, "all true states")
    flat = {**load_params_file(), "control_law": "pftc_stsmc", "duration": 0.5, "sensor.enabled": True,
            "sensor.noise_sd": 0.001, "sensor.seed": 3}
    sim = simulate(Scenario.from_params(flat))
    true_q = {stamp(m): m.position for m in truth}
    seen_q = {stamp(m): m.position for m in states}
    assert np.array_equal(np.array([true_q[k] for k in sorted(true_q)]), sim.q)            # bit-identical
    assert np.array_equal(np.array([seen_q[k] for k in sorted(seen_q)]), sim.q_measured)   # what it saw


# ----- fault detection ---------------------------------------------------------------------------
def test_the_detector_online_and_over_arrays_agree():
    from ftc_ros.laws.detection import FaultDetector
    t = np.arange(0, 1, 0.001)
    r = np.zeros((t.size, 3))
    r[(t > 0.3) & (t < 0.305), 0] = 9.0        # a spike shorter than the hold time: no detection
    r[t >= 0.5, 1] = 6.0
    online = FaultDetector(["a", "b", "c"], "observer", 5.0, 0.01)
    for ti, ri in zip(t, r):
        online.update(ti, ri)
    offline = FaultDetector(["a", "b", "c"], "observer", 5.0, 0.01).run(t, r)
    assert [d["joint"] for d in online.detections] == [d["joint"] for d in offline] == ["b"]
    assert online.detections[0]["t"] == pytest.approx(offline[0]["t"]) == pytest.approx(0.51)


def test_simulate_reports_when_and_where_each_estimate_sees_the_fault():
    runs = {law: simulate(Scenario.paper(law, duration=6.0)).summary("simulate")
            for law in ("aftc_stsmc", "nn_stsmc", "ftsmc")}
    aftc = runs["aftc_stsmc"]["detections"]
    assert aftc and aftc[0]["joint"] == "joint2" and aftc[0]["source"] == "observer" and 5.0 < aftc[0]["t"] < 5.2
    assert all(d["t"] >= 5.0 for d in runs["nn_stsmc"]["detections"]) and runs["nn_stsmc"]["detections"]
    assert runs["ftsmc"]["detections"] == []   # no estimate, no diagnosis
    quiet = simulate(Scenario.paper("aftc_stsmc", duration=6.0, **{"fault.enabled": False})).summary("simulate")
    assert quiet["detections"] == []           # no false alarm without a fault


def test_the_controller_publishes_its_diagnosis(graph):
    diag = graph.watch("/controller/diagnostics", DiagnosticArray)
    _, plant = graph.start_loop("aftc_stsmc", plant=("-p", "fault.onset:=0.5"), duration=1.0)
    assert plant.wait(timeout=120) == 0, graph.logs()
    graph.wait_for(lambda: diag, 20, "a diagnosis")
    values = {kv.key: kv.value for kv in diag[-1].status[0].values}
    assert values["detection0.joint"] == "joint2" and values["detection0.source"] == "observer"
    assert 0.5 < float(values["detection0.t"]) < 0.7 and diag[-1].status[0].level == DiagnosticStatus.WARN
    sim = simulate(Scenario.paper("aftc_stsmc", duration=1.0, **{"fault.onset": 0.5})).summary("simulate")
    assert float(values["detection0.t"]) == pytest.approx(sim["detections"][0]["t"], abs=1e-9)   # same rule


# ----- a lossy link ------------------------------------------------------------------------------
def test_the_lockstep_link_delays_and_holds_deterministically():
    from ftc_ros.run.link import LockstepLink
    link = LockstepLink(state_delay=2, command_delay=1)
    seen = [link.state(k, np.array([float(k)]), np.array([0.0]))[0][0] for k in range(5)]
    assert seen == [0.0, 0.0, 0.0, 1.0, 2.0]
    assert link.state(4, np.array([99.0]), np.array([0.0]))[0][0] == 2.0       # a re-sent state: the same
    applied = [link.command(k, np.array([10.0 + k]))[0] for k in range(4)]
    assert applied == [0.0, 10.0, 11.0, 12.0]
    lossy = LockstepLink(state_drop=1.0)
    lossy.state(0, np.array([1.0]), np.array([0.0]))
    assert lossy.state(1, np.array([2.0]), np.array([0.0]))[0][0] == 1.0      # lost: the last one stays


@pytest.mark.parametrize("name, value", [("link.state_drop", 1.5), ("link.command_delay", -0.001),
                                         ("link.state_delay_periods", -1), ("link.mode", "udp")])
def test_a_bad_link_value_is_refused(name, value):
    from ftc_ros.params.link import check_link
    with pytest.raises(ValueError, match=name):
        check_link({name: value})


def test_plant_link_controller_in_lockstep_equals_simulate(graph):
    states = graph.watch("/joint_states", JointState)
    relay = ("-r", "/joint_states:=/link/joint_states", "-r", "/joint_commands:=/link/joint_commands")
    link_args = ("-p", "link.state_delay_periods:=2", "-p", "link.command_delay_periods:=1", "-p",
                 "link.command_drop:=0.05", "-p", "link.seed:=4")
    graph.start("link_node", *link_args)
    _, plant = graph.start_loop("pftc_stsmc", controller=relay, observers=1, duration=0.5)   # link + observer
    assert plant.wait(timeout=120) == 0, graph.logs()
    stamp = lambda m: m.header.stamp.sec * 10**9 + m.header.stamp.nanosec  # noqa: E731
    graph.wait_for(lambda: len({stamp(m) for m in states}) >= 501, 10, "all states")
    flat = {**load_params_file(), "control_law": "pftc_stsmc", "duration": 0.5, "link.state_delay_periods": 2,
            "link.command_delay_periods": 1, "link.command_drop": 0.05, "link.seed": 4}
    sim = simulate(Scenario.from_params(flat))
    plain = simulate(Scenario.from_params({**flat, "link.state_delay_periods": 0, "link.command_delay_periods": 0,
                                           "link.command_drop": 0.0}))
    q = {stamp(m): m.position for m in states}
    got = np.array([q[k] for k in sorted(q)])
    assert np.array_equal(got, sim.q) and not np.array_equal(got, plain.q)   # the link acted, as simulate's


def test_in_realtime_the_link_delays_duplicates_and_the_plant_sees_it(graph, tmp_path):
    """A real network in real time: 2 ms each way, 1 ms of jitter, 20 % duplicated commands. The
    plant's own figures show the round trip (latency) and the duplicates it counted and ignored."""
    import json
    relay = ("-r", "/joint_states:=/link/joint_states", "-r", "/joint_commands:=/link/joint_commands")
    graph.start("link_node", "-p", "link.mode:=realtime", "-p", "link.state_delay:=0.002", "-p",
                "link.command_delay:=0.002", "-p", "link.jitter:=0.001", "-p", "link.duplicate:=0.2", "-p",
                "link.seed:=1")
    graph.start("trajectory_node", "-p", "use_sim_time:=true")
    graph.start("controller_node", "-p", "use_sim_time:=true", "-p", "control_law:=pftc_stsmc", *relay)
    summary = tmp_path / "summary.json"
    plant = graph.start("plant_node", "-p", "mode:=realtime", "-p", "duration:=3.0", "-p",
                        "wait_for_subscribers:=1", "-p", "command_timeout:=0.2", "-p", f"summary_file:={summary}")
    assert plant.wait(timeout=120) == 0, graph.logs()
    s = json.loads(summary.read_text())
    assert s["latency_p50_ms"] > 4.0             # 2 ms each way, plus the jitter, plus the loop
    # the link's copies, counted and never applied: the plant keeps the newest command only, so it sees the
    # copies that reach it before the next command (quiet: about 100 in 3 s; two busy processes: 80 of 2329)
    assert s["duplicate"] >= 10
    assert s["state"] == "done" and s["refused"] == 0
    # The brake held the arm until the first command came through the link; whether the loop then holds
    # 1 kHz is this machine's business (bench ros measures it), not this test's: not the whole run.
    assert s["brake_steps"] < s["steps"]


def test_the_realtime_link_delays_duplicates_drops_and_reorders_on_its_own_clock():
    """The realtime link without ROS: a fake clock and a seeded generator give an exact schedule."""
    from ftc_ros.run.link import RealtimeLink
    now = [0.0]
    base = {"link.reorder": 0.0, "link.duplicate": 0.0, "link.jitter": 0.0}
    link = RealtimeLink(base, np.random.default_rng(1), clock=lambda: now[0])
    link.offer("state", "a", 0.002, 0.0)
    assert link.due() == []
    now[0] = 0.0019
    assert link.due() == []
    now[0] = 0.002
    assert link.due() == ["a"]
    twice = RealtimeLink({**base, "link.duplicate": 1.0}, np.random.default_rng(1), clock=lambda: now[0])
    twice.offer("command", "c", 0.0, 0.0)
    assert twice.due() == ["c", "c"]
    lost = RealtimeLink(base, np.random.default_rng(1), clock=lambda: now[0])
    lost.offer("state", "x", 0.0, 1.0)
    assert lost.due() == []
    swapped = RealtimeLink({**base, "link.reorder": 1.0}, np.random.default_rng(1), clock=lambda: now[0])
    swapped.offer("state", "first", 0.0, 0.0)    # held back for the next one
    swapped.offer("state", "second", 0.0, 0.0)   # held too? no: one is held at a time, so this goes, then it
    assert swapped.due() == ["second", "first"]
    late = RealtimeLink({**base, "link.jitter": 0.001}, np.random.default_rng(3), clock=lambda: now[0])
    for i in range(50):
        late.offer("state", i, 0.001, 0.0)
    now[0] += 0.001
    early = len(late.due())
    now[0] += 0.001
    assert early < 50 and early + len(late.due()) == 50   # jitter spreads them over [delay, delay + jitter]

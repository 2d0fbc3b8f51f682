"""Every parameter that may change while running does what it says: each writable parameter of
/plant and /controller, changed by an event in the middle of a run, changes the run (in-process,
the code the nodes share); the ones that act on the ROS loop only are changed over ROS and seen
on /fault_status or in the plant's summary."""

from __future__ import annotations

import dataclasses
import functools
import json

import numpy as np
import pytest

from ftc_ros.laws import LAWS
from ftc_ros.params.schema import node_params
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

T_EVENT = 0.1
BASE = {"duration": 0.3, "fault.onset": 0.05}   # the paper's fault (joint 2) acts within the run

#: What makes a group of parameters matter (on top of BASE), by name prefix: the second fault and the
#: encoders are off in the paper's scenario, saturation needs limits the run meets, the brake's range
#: needs an arm that leaves it.
CONTEXT = {
    "fault2.": {"fault2.enabled": True, "fault2.joint": "joint1", "fault2.onset": 0.05, "fault2.rho.form": "sine",
                "fault2.rho.amplitude": 0.3, "fault2.rho.omega": 3.0, "fault2.bias.form": "sine",
                "fault2.bias.amplitude": 20.0, "fault2.bias.omega": 3.0},
    "sensor.": {"sensor.enabled": True, "sensor.joint": "all", "sensor.onset": 0.05, "sensor.noise_sd": 1e-4,
                "sensor.velocity_noise_sd": 1e-3, "sensor.bias": 1e-4, "sensor.drift": 1e-3, "sensor.dropout": 0.1},
    "actuator.": {"actuator.saturate": True, "actuator.effort_limits": [0.2, 10.0, 5.0]},   # met after the fault
    "safety.": {"fault.bias.offset": 3000.0, "fault.bias.form": "constant"},
}
#: Per name, on top of its group's: a parameter that matters only in one form of its signal.
NAME_CONTEXT = {f"{slot}.{part}.ramp_time": {f"{slot}.{part}.form": "ramp", f"{slot}.{part}.amplitude": 0.4}
                for slot in ("fault", "fault2") for part in ("rho", "bias")}
NAME_CONTEXT.update({"sensor.stuck": {"sensor.stuck": False}, "fault.onset_mode": {"fault.onset": 0.15},
                     "fault2.onset_mode": {"fault2.onset": 0.15}})
NAME_CONTEXT.update({f"{slot}.intermittent.duty": {f"{slot}.intermittent.period": 0.05}   # windows to shape
                     for slot in ("fault", "fault2")})
#: The laws with Remark 2's switching gains (delta, sat_mode): from their gains' declarations.
SWITCHING_LAWS = [law for law, cls in LAWS.items()
                  if {"delta", "sat_mode"} <= {f.name for f in dataclasses.fields(cls.Gains)}]
#: A valid other value for the strings (a number is scaled, a bool flipped, a list scaled element-wise).
OTHER = {"sensor.velocity": "differentiated",
         "fault.kind": "locked", "fault2.kind": "locked", "fault.onset_mode": "relative",
         "fault2.onset_mode": "relative", "fault.joint": "joint3", "fault2.joint": "joint3", "sensor.joint": "joint2",
         "fault.rho.form": "constant", "fault.bias.form": "constant", "fault2.rho.form": "constant",
         "fault2.bias.form": "constant", "control_law": "ftsmc", "sensor.seed": 7,
         "safety.velocity_factor": 1.0,   # tighter: the wild fault's arm meets it sooner
         # state-dependent gains: Eq. 54's clip acts only where |S| > delta, the anti-windup only at its limit
         **{f"{law}.delta": 1e-9 for law in SWITCHING_LAWS},
         "aftc_stsmc_aw.torque_limit": [1.0],
         **{f"{law}.sat_mode": ("clip", "boundary_layer") for law in SWITCHING_LAWS},
         **{f"{slot}.{part}.time_origin": ("absolute", "onset") for slot in ("fault", "fault2")
            for part in ("rho", "bias")}}
#: Parameters that act on the ROS loop only (what a message does, how often, how long to wait):
#: nothing of an in-process run depends on them; test_changes_over_ros changes them on a live plant.
ROS_ONLY = {"command_timeout", "wait_for_subscribers", "republish_period", "clock_period", "max_real_time_factor",
            "publish_signals", "signal_decimation"}


def other_value(name: str, value):
    if name in OTHER:
        other = OTHER[name]
        return next(v for v in other if v != value) if isinstance(other, tuple) else other
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return value * 1.5 + 0.05
    if isinstance(value, list):
        return [other_value(name, v) for v in value]
    raise AssertionError(f"no other value for {name} = {value!r}")


def writable(node: str) -> list[str]:
    params = node_params(node)
    return [n for n in params.defaults() if n not in params.read_only and n not in ROS_ONLY]


def arrays(run) -> list[np.ndarray]:
    out = [run.q, run.tau_cmd, run.tau_delivered]
    if run.q_measured is not None:
        out.append(run.q_measured)
    return out


def setting(name: str, law: str) -> dict:
    ctx = next((c for prefix, c in CONTEXT.items() if name.startswith(prefix)), {})
    return {**BASE, "control_law": law, **ctx, **NAME_CONTEXT.get(name, {})}


@functools.lru_cache(maxsize=64)
def unchanged(law: str, flat_json: str, extra_events: tuple[str, ...]):
    """The run without the change (shared by every parameter of one setting)."""
    return simulate(Scenario.paper(law, **{**json.loads(flat_json), "events": list(extra_events)}))


def effect(node: str, name: str, law: str = "nn_stsmc", extra_events: tuple[str, ...] = ()) -> bool:
    """Whether an event setting ``name`` at T_EVENT changes the run (against the same run without it)."""
    flat = setting(name, law)
    value = flat.get(name, node_params(node).defaults()[name])
    new = json.dumps(other_value(name, value))
    base = unchanged(law, json.dumps(flat, sort_keys=True), extra_events)
    changed = simulate(Scenario.paper(law, **{**flat, "events": [f"{T_EVENT}:/{node}:{name}={new}",
                                                                   *extra_events]}))
    if len(base.t) != len(changed.t):
        return True
    return any(not np.array_equal(a, b, equal_nan=True) for a, b in zip(arrays(base), arrays(changed)))


@pytest.mark.parametrize("name", writable("plant"))
def test_every_writable_plant_parameter_changes_the_run(name):
    assert effect("plant", name), f"/plant {name}: accepted while running, and the run is the same"


LAWS_GAINS = [n for n in writable("controller") if "." in n and not n.startswith("detection.")]


@pytest.mark.parametrize("name", LAWS_GAINS)
def test_every_gain_changes_the_run_of_its_law(name):
    """A gain of the active law from the next period; of another law once that law is switched in."""
    law = name.split(".", 1)[0]
    switch = (f"{T_EVENT + 0.05}:/controller:control_law={law}",) if law != "nn_stsmc" else ()
    assert effect("controller", name, "nn_stsmc", switch), f"/controller {name}: accepted, and nothing changed"


@pytest.mark.parametrize("name", [n for n in writable("controller") if n not in LAWS_GAINS])
def test_every_other_writable_controller_parameter_changes_the_run(name):
    law = "aftc_stsmc" if name.startswith("detection.") and "nn_" not in name else "nn_stsmc"
    switch = ("0.2:/controller:control_law=ftsmc",) if name == "switch_blend_time" else ()
    if name.startswith("detection."):   # detections are the effect: the same rule over the run
        # the settle time acts after a law switch: AFTC switched in during the fault
        switch = ["0.35:/controller:control_law=aftc_stsmc"] if name == "detection.settle_time" else []
        law = "nn_stsmc" if switch else law
        flat = {**setting(name, law), "duration": 1.0, "fault.onset": 0.3}
        value = flat.get(name, node_params("controller").defaults()[name])
        base = simulate(Scenario.paper(law, **{**flat, "events": switch}))
        new = 1e6 if name.endswith("_threshold") else other_value(name, value)   # a threshold no residual meets
        changed = simulate(Scenario.paper(law, **{**flat, "events": [f"0.05:/controller:{name}={json.dumps(new)}",
                                                                     *switch]}))
        assert base.detections != changed.detections, (name, base.detections, changed.detections)
        return
    if name == "max_effort":   # below what the law asks: it refuses its own output
        changed = simulate(Scenario.paper(law, **{**BASE, "events": [f"{T_EVENT}:/controller:max_effort=1.0"]}))
        assert changed.run["controller_refused"] > 0
        return
    assert effect("controller", name, law, switch), f"/controller {name}: accepted, and nothing changed"


def test_the_parameters_of_the_ros_loop_change_it_while_running(graph):
    """The ROS_ONLY parameters, set with the parameter services on a live lockstep graph: each is seen
    to act (on /clock, on the pace of sim time, on the controller's signals, on the plant's start)."""
    import time

    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    from ftc_ros.nodes.common import from_stamp
    clock, states = graph.watch("/clock", Clock), graph.watch("/joint_states", JointState)
    signals = graph.watch("/controller/tracking_error", JointState)
    now = graph.watch_newest("/joint_states", JointState)   # the pace, without the views' backlog
    graph.start_loop("ftsmc", plant=("-p", "wait_for_subscribers:=9"), observers=4)   # never enough: it waits
    graph.wait_for(lambda: graph.get_param("/plant", "wait_for_subscribers") == 9, 60, "the plant up")
    assert not states or max(from_stamp(m.header.stamp) for m in list(states)) == 0   # waiting at t = 0
    assert graph.set_params("/plant", wait_for_subscribers=1)[0].successful
    graph.wait_for(lambda: states and from_stamp(states[-1].header.stamp) > 200_000_000, 60, "the run started")

    def spaced(box, gap_ns: int, k: int = 5) -> bool:
        """The newest ``k`` gaps between distinct stamps of ``box`` are all ``gap_ns`` (a change counts from the
        loop's own time, which is ahead of this test's view under load: the newest samples tell, not a window)."""
        stamps = sorted({from_stamp(m.clock if hasattr(m, "clock") else m.header.stamp) for m in list(box)})
        gaps = np.diff(stamps[-(k + 1):]) if len(stamps) > k else []
        return len(gaps) == k and all(abs(g - gap_ns) < 500_000 for g in gaps)

    assert graph.get_param("/plant", "clock_period") == 0.01
    assert graph.set_params("/plant", clock_period=0.02)[0].successful   # /clock at 50 Hz of sim time
    graph.wait_for(lambda: spaced(clock, 20_000_000), 60, "/clock every 20 ms of sim time")
    assert graph.set_params("/controller", signal_decimation=50)[0].successful
    graph.wait_for(lambda: spaced(signals, 50_000_000), 60, "the signals every 50th step")   # 1 kHz / 50
    assert graph.set_params("/controller", publish_signals=False)[0].successful

    def newest(box):
        return max(from_stamp(m.header.stamp) for m in list(box))
    # None since: sim time goes on a whole second past the newest signal (this test's views of the two topics
    # may lag each other under load, so no mark of one is compared with the other; signals still going out
    # every 50 ms would never fall a second behind the states)
    graph.wait_for(lambda: newest(states) > newest(signals) + 1_000_000_000, 60, "1 s of states with no signal")
    assert graph.set_params("/plant", max_real_time_factor=0.5)[0].successful   # half real time
    start = from_stamp(now[-1].header.stamp) + 500_000_000   # the pace changed by then
    graph.wait_for(lambda: from_stamp(now[-1].header.stamp) > start, 60, "0.5 s of sim time at half speed")
    t0, s0 = time.monotonic(), from_stamp(now[-1].header.stamp)
    graph.wait_for(lambda: from_stamp(now[-1].header.stamp) > s0 + 4_000_000_000, 60, "4 s of sim time")
    # 4 s of sim time take 8 s of wall time; the newest-only view lags the loop by a turn of this test's
    # executor at most, so the bound leaves 3 s for it (a loop at full speed takes well under 1 s here)
    assert time.monotonic() - t0 >= 5.0

"""Parameter changes at sim times (--event): parsed and checked early, applied at exactly one period,
the same in simulate and over ROS."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from ftc_ros.bag.reader import read_run
from ftc_ros.params.events import ParamEvent, Schedule, parse_event, parse_events
from ftc_ros.params.schema import check_events
from ftc_ros.rules import EventError
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

CLI = [sys.executable, "-m", "ftc_ros.cli"]


def cli(*args, timeout=300):
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=timeout, env=env)


def test_an_event_reads_back_from_its_text():
    e = parse_event("12.0:/controller:control_law=aftc_stsmc")
    assert e == ParamEvent(12.0, "/controller", "control_law", "aftc_stsmc")
    assert parse_event(e.text()) == e
    assert parse_event("5:plant:fault.bias.offset=30").value == 30 and parse_event("5:plant:x=1").node == "/plant"
    for v in ([1.0, 2.0], True, 0.5, "sine"):
        ev = ParamEvent(1.5, "/plant", "n", v)
        assert parse_event(ev.text()) == ev


@pytest.mark.parametrize("text, why", [
    ("12.0:/controller:control_law", "T:NODE:NAME=VALUE"),
    ("abc:/plant:fault.onset=1", "not a number"),
    ("-1:/plant:fault.onset=1", "finite number of seconds"),
    ("nan:/plant:fault.onset=1", "finite number of seconds"),
    ("1:/robot:fault.onset=1", "unknown node"),
])
def test_a_malformed_event_is_refused_with_the_reason(text, why):
    with pytest.raises(EventError, match=why):
        parse_event(text)


@pytest.mark.parametrize("text, why", [
    ("1:/plant:fault.onsett=2", "did you mean fault.onset"),
    ("1:/plant:mode=realtime", "read-only"),
    ("1:/trajectory:trajectory.omega=2", "read-only"),
    ("1:/plant:fault.enabled='false'", "true or false"),
    ("1:/controller:control_law=3", "a string"),
])
def test_an_event_the_node_would_refuse_is_refused_before_the_run(text, why):
    with pytest.raises(EventError, match=why):
        check_events(parse_events([text]))


def test_event_values_are_checked_against_the_rules_as_they_will_apply():
    flat = {**Scenario.paper("nn_stsmc").params, "events": ["2:/plant:fault.rho.offset=1.5"]}
    with pytest.raises(EventError, match="fault.rho"):
        Scenario.from_params(flat)
    flat["events"] = ["2:/controller:nn_stsmc.eta=-1"]
    with pytest.raises(EventError, match="eta"):
        Scenario.from_params(flat)


def test_the_schedule_hands_out_each_event_once_at_the_first_period_at_or_after_its_time():
    events = parse_events(["0.0015:/plant:fault.onset=1", "0.001:/controller:control_law=ftsmc",
                           "0.001:/plant:fault.onset=2"])
    assert [e.t for e in events] == [0.001, 0.001, 0.0015]   # time order, stable
    assert [e.value for e in Schedule(events).due(1_000_000)] == ["ftsmc", 2]   # same T: the order given
    late = Schedule(events, "/plant")
    assert [e.value for e in late.due(1_000_000)] == [2] and [e.value for e in late.due(2_000_000)] == [1]
    assert late.due(3_000_000) == [] and len(late) == 0


def test_an_event_at_zero_is_the_same_run_as_the_setting():
    """Invariant: a change at t = 0 acts from the first period, exactly as if it had been set."""
    base = Scenario.paper("pftc_stsmc", duration=0.5, **{"fault.onset": 0.1})
    as_event = simulate(Scenario.from_params({**base.params, "events": ["0:/plant:fault.enabled=false"]}))
    as_set = simulate(Scenario.from_params({**base.params, "fault.enabled": False}))
    assert as_event.metrics()["mse"] == as_set.metrics()["mse"]
    assert simulate(base).metrics()["mse"] != as_set.metrics()["mse"]
    assert as_event.events == [{"t": 0.0, "node": "/plant", "name": "fault.enabled", "value": False}]


def test_a_law_switch_event_is_a_scheduled_switch():
    sc = Scenario.paper("nn_stsmc", duration=0.4, **{"fault.onset": 0.1})
    by_event = simulate(Scenario.from_params({**sc.params, "switch_blend_time": 0.0,
                                              "events": ["0.2:/controller:control_law=ftsmc"]}))
    by_switch = simulate(sc, switches=[(0.2, "ftsmc")])
    assert by_event.metrics()["mse"] == by_switch.metrics()["mse"]


def test_events_over_ros_land_where_simulate_puts_them_bit_for_bit(tmp_path):
    """A law switch and a fault change while the experiment runs: the bag equals simulate with the same
    events, and the report shows each at its time."""
    args = ["--duration", "1", "--set", "fault.onset=0.3", "--event", "0.5:/controller:control_law=aftc_stsmc",
            "--event", "0.6:/plant:fault.bias.offset=30.0"]
    res = cli("experiment", "--laws", "nn_stsmc", "--ensemble", "0", "--out", str(tmp_path), *args)
    assert res.returncode == 0, res.stderr[-3000:]
    sim = cli("simulate", "--law", "nn_stsmc", "--json", *args)
    assert sim.returncode == 0, sim.stderr
    want = json.loads(sim.stdout)["runs"][0]
    run = read_run(tmp_path / "nn_stsmc" / "bag")
    assert run.metrics()["mse"] == want["mse"]
    changes = [(e["t"], e["node"], e["name"], e["value"]) for e in run.events]
    assert changes == [(0.5, "/controller", "control_law", "aftc_stsmc"), (0.6, "/plant", "fault.bias.offset", 30.0)]
    assert [(e["t"], e["name"]) for e in want["events"]] == [(0.5, "control_law"), (0.6, "fault.bias.offset")]


def test_a_bad_event_is_one_line_and_exit_2_before_anything_runs(tmp_path):
    for args in (["--event", "1:/plant:fault.onsett=2"], ["--event", "x"], ["--event", "1:/plant:fault.rho.offset=2"]):
        for command in (["simulate", "--law", "ftsmc"], ["experiment", "--laws", "ftsmc", "--out", str(tmp_path)]):
            res = cli(*command, *args)
            assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
            assert len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert not (tmp_path / "ftsmc").exists()


def test_a_change_of_the_safety_range_while_running_takes_effect():
    """safety.* are writable while running: the brake uses the new range from the next period (it kept
    the range built at start, and the change did nothing)."""
    from ftc_ros.run.plant_run import LockstepRun
    from ftc_ros.run.scenario import plant_change
    sc = Scenario.paper("ftsmc", duration=0.3)
    run = LockstepRun(sc.make_plant(), safe=sc.safe_range())
    flat = {**sc.params, "safety.velocity_factor": 1.0, "safety.position_margin": 0.1}
    plant_change(flat, {"safety.velocity_factor", "safety.position_margin"}, sc.model, 0.0).apply(run.plant, None, run)
    limits = sc.model.model
    assert np.array_equal(run.safe.velocity, limits.velocityLimit) and np.array_equal(
        run.safe.upper, limits.upperPositionLimit + 0.1)
    wild = {"fault.onset": 0.1, "fault.bias.offset": 3000.0, "fault.bias.form": "constant"}
    before = simulate(Scenario.paper("ftsmc", duration=0.6, **wild))
    after = simulate(Scenario.paper("ftsmc", duration=0.6, events=["0.05:/plant:safety.velocity_factor=1.0"],
                                    **wild))
    assert before.run["brake_steps"] > 0 and after.run["brake_steps"] != before.run["brake_steps"]


def test_a_gain_of_a_law_not_active_takes_effect_when_that_law_becomes_active():
    switch = "0.2:/controller:control_law=aftc_stsmc"
    gain = "aftc_stsmc.k1=[120.0, 120.0, 150.0]"
    changed_while_inactive = simulate(Scenario.paper("ftsmc", duration=0.4, events=[f"0.1:/controller:{gain}", switch]))
    set_from_start = simulate(Scenario.paper("ftsmc", duration=0.4, events=[switch],
                                             **{"aftc_stsmc.k1": [120.0, 120.0, 150.0]}))
    untouched = simulate(Scenario.paper("ftsmc", duration=0.4, events=[switch]))
    assert np.array_equal(changed_while_inactive.q, set_from_start.q)
    assert not np.array_equal(changed_while_inactive.q, untouched.q)

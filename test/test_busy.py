"""Same answer on a busy machine, or a loud no: isolation, complete records, the pace.

Each test starts real node processes (or whole ``ftc-ros experiment`` runs) and asserts on what
they leave: bags, their completeness, exit codes and messages. No wall-clock thresholds: waits
are on conditions with deadlines.
"""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from ftc_ros.bag.completeness import StampSet, Tally, completeness, holes
from ftc_ros.bag.reader import read_run
from ftc_ros.cli.graph import (
    DomainBusy,
    DomainLease,
    GraphRunner,
    foreign_before_plant,
    read_json,
    read_ready_file,
    requested_domain,
)

CLI = [sys.executable, "-m", "ftc_ros.cli"]


def run_cli(*args, env=None, timeout=300):
    env = env or {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}   # the command picks its own
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=timeout, env=env)


def simulate_mse(law: str, duration: float) -> dict:
    res = run_cli("simulate", "--law", law, "--duration", str(duration), "--json")
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)["runs"][0]["mse"]


# ----- domains --------------------------------------------------------------------------------------
def test_a_domain_is_held_by_one_process_at_a_time(tmp_path, monkeypatch):
    monkeypatch.setenv("FTC_ROS_LOCK_DIR", str(tmp_path))
    first = DomainLease.reserve()
    assert 1 <= first.domain <= 100
    with pytest.raises(DomainBusy, match=f"ROS_DOMAIN_ID {first.domain} is in use by another ftc_ros graph"):
        DomainLease.reserve(first.domain)
    others = [DomainLease.reserve() for _ in range(5)]
    assert len({first.domain, *(o.domain for o in others)}) == 6   # never the same one twice
    code = (f"from ftc_ros.cli.graph import DomainLease, DomainBusy\ntry:\n DomainLease.reserve({first.domain})\n"
            "except DomainBusy as e:\n print('busy', e)\n")   # another process sees the lock too
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ, FTC_ROS_LOCK_DIR=str(tmp_path)))
    assert out.stdout.startswith("busy"), out
    first.release()
    again = DomainLease.reserve(first.domain)   # free once released (a killed holder frees it too)
    assert again.domain == first.domain
    for lease in (again, *others):
        lease.release()


def test_a_domain_is_reserved_through_domain_coordinator_as_ros_tests_reserve_theirs(tmp_path, monkeypatch):
    """The lease holds domain_coordinator's port (another ROS test cannot take the domain), and a domain
    another process holds through domain_coordinator (an other package's colcon test) is never picked."""
    domain_coordinator = pytest.importorskip("domain_coordinator")
    monkeypatch.setenv("FTC_ROS_LOCK_DIR", str(tmp_path))
    ours = DomainLease.reserve()
    with pytest.raises(RuntimeError):   # the port of our domain is bound: theirs is refused
        with domain_coordinator.domain_id(selector=lambda: ours.domain):
            pass
    code = ("import sys, domain_coordinator\n"
            "with domain_coordinator.domain_id() as d:\n print(d, flush=True)\n sys.stdin.read()\n")
    others = [subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               text=True) for _ in range(3)]
    try:
        theirs = {int(p.stdout.readline()) for p in others}   # 3 domains held elsewhere, through the ports only
        import ftc_ros.cli.graph as graph_module
        window = range(min(theirs), max(theirs) + 4)   # theirs and a few more: the rest of 1-100 stays free
        monkeypatch.setattr(graph_module, "DOMAINS", window)
        leases = []
        with pytest.raises(DomainBusy, match="domain_coordinator"):   # every domain left in the window, then none
            while True:
                leases.append(DomainLease.reserve())
        assert leases and not theirs & {lease.domain for lease in leases} and ours.domain not in theirs
        for lease in leases:
            lease.release()
    finally:
        for p in others:
            p.communicate("")
    ours.release()
    with domain_coordinator.domain_id(selector=lambda: ours.domain) as d:   # released: free for them again
        assert d == ours.domain


def test_the_users_domain_is_honoured_and_checked():
    assert requested_domain(None, {"ROS_DOMAIN_ID": "17"}) == 17
    assert requested_domain(5, {"ROS_DOMAIN_ID": "17"}) == 5
    assert requested_domain(None, {}) is None and requested_domain(None, {"ROS_DOMAIN_ID": " "}) is None
    with pytest.raises(DomainBusy, match="not an integer"):
        requested_domain(None, {"ROS_DOMAIN_ID": "abc"})
    with pytest.raises(DomainBusy, match="out of range"):
        DomainLease.reserve(300)


def test_another_graph_is_a_plant_before_ours_a_state_publisher_or_a_second_controller(tmp_path):
    ours = ["/controller", "/recorder", "/trajectory"]
    assert foreign_before_plant(ours, {"/joint_commands": ["/controller"]}) == []
    assert foreign_before_plant([*ours, "/plant"], {}) == ["/plant"]
    assert foreign_before_plant([*ours, "/controller"], {}) == ["/controller", "/controller"]
    assert foreign_before_plant([*ours, "/recorder", "/trajectory"], {}) == ["/trajectory", "/trajectory",
                                                                             "/recorder", "/recorder"]   # orphans
    assert foreign_before_plant(ours, {"/clock": ["/sim"]}) == ["/sim (publishes /clock)"]
    assert foreign_before_plant(ours, {"/joint_commands": ["/controller", "/teleop"]}) == [
        "/controller (publishes /joint_commands)", "/teleop (publishes /joint_commands)"]
    ready = tmp_path / "ready"   # what the recorder writes
    ready.write_text("/joint_commands 1\n/reference 1\nnode /controller\nnode /plant\n"
                     "node /plant publishes /joint_states\n")
    topics, nodes, publishers = read_ready_file(ready)
    assert topics == {"/joint_commands": 1, "/reference": 1} and nodes == ["/controller", "/plant"]
    assert publishers == {"/joint_states": ["/plant"]}


def test_two_experiments_at_once_are_isolated_complete_and_equal_simulate(tmp_path):
    """Default flags, started together: two domains, two complete bags, both bit-identical to simulate."""
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    procs = [subprocess.Popen([*CLI, "experiment", "--laws", "ftsmc", "--duration", "1", "--ensemble", "0",
                               "--out", str(tmp_path / name)], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for name in ("a", "b")]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (_, err) in zip(procs, outs):
        assert p.returncode == 0, err[-3000:]
    domains = {yaml.safe_load((tmp_path / n / "ftsmc" / "run.yaml").read_text())["provenance"]["ros_domain_id"]
               for n in ("a", "b")}
    assert len(domains) == 2
    want = simulate_mse("ftsmc", 1.0)
    for name in ("a", "b"):
        run = read_run(tmp_path / name / "ftsmc" / "bag")
        assert run.metrics()["mse"] == want   # bit for bit
        report = run.completeness
        assert report["complete"] and report["mode"] == "lockstep" and report["steps"] == 1000
        assert report["topics"]["/joint_states"]["recorded"] == 1001
        assert report["topics"]["/joint_commands"]["recorded"] == 1000
        assert report["topics"]["/reference"]["recorded"] == report["topics"]["/reference"]["expected"] == 5
        meta = yaml.safe_load((tmp_path / name / "ftsmc" / "bag" / "metadata.yaml").read_text())
        assert json.loads(meta["rosbag2_bagfile_information"]["custom_data"]["completeness"]) == report
        summary = read_json(tmp_path / name / "ftsmc" / "plant_summary.json")
        assert summary["foreign"] == 0 and len(summary["command_publishers_seen"]) == 1


def test_a_foreign_plant_on_the_domain_stops_the_experiment_before_it_runs(tmp_path):
    """A plant started by hand on a domain no ftc_ros lock holds: the experiment says so and runs nothing."""
    lease = DomainLease.reserve()
    domain = lease.domain
    with GraphRunner(tmp_path / "foreign", lease, label="foreign graph") as foreign:
        foreign.start("plant", "plant_node", ["-p", "wait_for_subscribers:=5"])   # waits, never runs
        foreign.wait_until(lambda: "lockstep plant" in foreign.tail("plant"), 120, "the foreign plant to be up")
        lease.release()   # someone else's graph: no lock, only DDS says it is there
        res = run_cli("experiment", "--laws", "ftsmc", "--duration", "1", "--ensemble", "0", "--domain-id",
                      str(domain), "--out", str(tmp_path / "exp"))
    assert res.returncode == 1, res.stderr
    assert f"ROS_DOMAIN_ID {domain} has another graph on it" in res.stderr
    # it names what discovery showed first: the node /plant, or its publishers of /joint_states or /clock
    assert any(found in res.stderr for found in ("/plant", "/joint_states", "/clock")), res.stderr
    assert not (tmp_path / "exp" / "ftsmc" / "plant_summary.json").exists()


# ----- complete records ---------------------------------------------------------------------------
def test_completeness_counts_what_the_run_published():
    def header(ns):   # a CDR message that opens with a stamp (all Tally reads)
        return b"\x00\x01\x00\x00" + struct.pack("<iI", *divmod(ns, 1_000_000_000))
    tally = Tally()
    for k in range(11):
        tally.add("/joint_states", header(k * 1_000_000))
    for k in range(10):
        if k != 4:
            tally.add("/joint_commands", header(k * 1_000_000))
    for k in (0, 4, 8):
        tally.add("/reference", header(k * 1_000_000))
    tally.add("/clock", header(0))
    assert tally.newest["/joint_states"] == 10_000_000 and "/clock" not in tally.stamps
    report = completeness(tally, steps=10, period_s=0.001, mode="lockstep", window=4)
    topics = report["topics"]
    assert topics["/joint_states"]["missing"] == 0 and topics["/reference"]["expected"] == 3
    assert topics["/joint_commands"] == {"messages": 9, "expected": 10, "recorded": 9, "missing": 1,
                                         "first_missing": 0.004}
    assert topics["/clock"]["expected"] is None and not report["complete"]
    assert holes(report) == ["/joint_commands: 9 of 10 recorded, first missing at t=0.004 s"]
    unknown = completeness(tally, steps=None, period_s=0.001, mode=None)
    assert not unknown["known"] and not unknown["complete"] and "steps" in unknown["why_unknown"]


@settings(max_examples=300, deadline=None)
@given(period=st.sampled_from([1, 3, 1_000_000]), ks=st.lists(st.integers(-20, 80), max_size=120),
       start=st.integers(-10, 30), count=st.integers(0, 90), stride=st.sampled_from([1, 2, 4]))
def test_the_stamp_set_holds_exactly_what_was_added(period, ks, start, count, stride):
    """A lockstep run's stamps cost one run of memory, and membership and the expected-stamp count
    equal a plain set's whatever the order, repeats and holes."""
    stamps = [k * period for k in ks]
    held = StampSet()
    for s in stamps:
        held.add(s)
    want = range(start * period, (start + count) * period, period * stride)
    assert np.array_equal(held.present(want), np.array([w in set(stamps) for w in want], dtype=bool))
    assert all(s in held for s in stamps) and all((s in held) == (s in set(stamps)) for s in range(-30, 90))


def test_a_long_lockstep_run_costs_the_tally_one_run_per_topic():
    held = StampSet()
    for k in range(200_000):
        held.add(k * 1_000_000)
        held.add(k * 1_000_000)   # a re-send
    assert len(held.runs) == 1 and held.present(range(0, 200_000 * 1_000_000, 1_000_000)).all()


def record(tmp_path: Path, name: str, plant: list[str], recorder: list[str], duration: float = 0.6) -> Path:
    out = tmp_path / name
    with GraphRunner(out, label=name) as graph:
        graph.start_run("ftsmc", plant=["-p", f"duration:={duration}", "-p", f"summary_file:={out}/summary.json",
                                        *plant], recorder=["-p", f"output:={out}/bag", *recorder])
        graph.wait_plant(out / "summary.json", duration, 300)
    return out / "bag"


def test_a_slow_recorder_misses_nothing_in_lockstep_and_a_hole_is_refused(tmp_path):
    """A recorder that drains its small queues once a second: in the gate, the bag is whole (and equals
    simulate); out of it (wait_for_recorder false), the bag has holes and report refuses it, exit 2,
    naming topic, count and first missing stamp, unless --allow-gaps."""
    slow = ["-p", "batch_period:=1.0", "-p", "queue_depth:=300"]
    gated = record(tmp_path, "gated", ["-p", "recorder_lead:=200"], slow)
    run = read_run(gated)
    assert run.completeness["complete"], holes(run.completeness)
    assert run.metrics()["mse"] == simulate_mse("ftsmc", 0.6)
    assert read_json(tmp_path / "gated" / "summary.json")["recorder_waits"] > 0   # the gate did hold the loop

    holed = record(tmp_path, "free", ["-p", "wait_for_recorder:=false"], ["-p", "batch_period:=1.0", "-p",
                                                                          "queue_depth:=20"])
    res = run_cli("report", str(holed))
    assert res.returncode == 2 and "a lockstep bag with a hole" in res.stderr, res.stderr
    assert "/joint_states:" in res.stderr and "first missing at t=" in res.stderr
    assert "Traceback" not in res.stderr
    res = run_cli("report", str(holed), "--allow-gaps", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)["runs"][0]
    assert out["completeness"]["mode"] == "lockstep" and not out["completeness"]["complete"] and out["lost"]


def test_max_real_time_factor_paces_the_lockstep_loop(tmp_path):
    """At half real time, 0.5 s of sim takes at least 1 s of wall time (a lower bound: load only adds),
    and the numbers are simulate's."""
    out = tmp_path / "paced"
    with GraphRunner(out, label="paced") as graph:
        graph.start_run("ftsmc", plant=["-p", "duration:=0.5", "-p", f"summary_file:={out}/summary.json", "-p",
                                        "max_real_time_factor:=0.5"], recorder=["-p", f"output:={out}/bag"])
        summary = graph.wait_plant(out / "summary.json", 0.5, 300)
    assert summary["steps"] == 500 and summary["pace_waits"] > 100 and summary["max_real_time_factor"] == 0.5
    assert summary["wall_s"] >= 1.0 * 0.98
    assert read_run(out / "bag").metrics()["mse"] == simulate_mse("ftsmc", 0.5)

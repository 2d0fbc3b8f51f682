"""cpu_affinity (as ros2_control's): the rule, the runner's choice of CPUs, and real nodes pinned."""

import os
from pathlib import Path

import pytest

from ftc_ros.rules import cpu_list
from ftc_ros.run.machine import cpu_busy, lockstep_cpus


def test_the_rule():
    rule = cpu_list()
    for ok in ([-1], [0], [0, 1], [1023]):
        assert rule.check(ok), ok
    for bad in ([], [-1, 0], [0, 0], [1024], [-2], [True], [0.0], "0", None):
        assert not rule.check(bad), bad


def test_lockstep_cpus_takes_the_two_least_busy():
    assert lockstep_cpus({0, 1, 2, 3}, {0: 0.9, 1: 0.1, 2: 0.5, 3: 0.05}) == (3, 1)
    assert lockstep_cpus({0, 1}, {}) == (0, 1)            # nothing known: in order
    assert lockstep_cpus({2, 5}, {2: 0.7, 5: 0.7}) == (2, 5)
    assert lockstep_cpus({0}, {0: 0.0}) is None


def test_cpu_busy_reads_every_cpu():
    busy = cpu_busy(0.05)
    assert set(busy) >= os.sched_getaffinity(0) and all(0.0 <= v <= 1.0 for v in busy.values())


def allowed_cpus(pid: int) -> set[frozenset[int]]:
    """The CPU sets of every thread of a process."""
    out = set()
    for tid in os.listdir(f"/proc/{pid}/task"):
        out.add(frozenset(os.sched_getaffinity(int(tid))))
    return out


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs two CPUs to tell pinned from not")
def test_nodes_pin_every_thread_and_refuse_nothing_for_a_cpu_they_cannot_use(graph):
    """The controller on one CPU: every thread of it there (its DDS threads too). The plant asked for a
    CPU this machine does not have: it says so and runs unpinned, and the loop runs all the same."""
    cpu = min(os.sched_getaffinity(0))
    ctrl, plant = graph.start_loop("ftsmc", controller=("-p", f"cpu_affinity:=[{cpu}]"),
                                   plant=("-p", "cpu_affinity:=[1023]"), duration=0.3)
    assert plant.wait(timeout=120) == 0, graph.logs()
    assert allowed_cpus(ctrl.pid) == {frozenset({cpu})}
    log = Path(plant.log_path).read_text()
    assert "cpu_affinity [1023]: this process may only use CPUs" in log and "running unpinned" in log


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs two CPUs")
def test_a_pinned_run_puts_the_ping_pong_on_one_cpu_and_the_recorder_on_another(tmp_path):
    """GraphRunner.start_run(pin=True), as ``ftc-ros experiment --pin`` starts a run: every thread of the
    plant, the controller and the trajectory on the CPU it chose, the recorder's on the other."""
    from ftc_ros.cli.graph import GraphRunner
    with GraphRunner(tmp_path, label="pinned run") as graph:
        plant = graph.start_run("ftsmc", recorder=["-p", f"output:={tmp_path / 'bag'}"], pin=True,
                                plant=["-p", "duration:=0.0"])
        loop, rec = graph.pinned
        assert loop != rec
        want = {"plant": loop, "controller": loop, "trajectory": loop, "recorder": rec}
        for role, cpu in want.items():   # each node pins itself at the end of its start-up
            graph.wait_until(lambda role=role, cpu=cpu: allowed_cpus(graph.procs[role].pid) == {frozenset({cpu})},
                             60, f"the {role} on CPU {cpu}")
        assert plant.poll() is None

"""Where a lockstep step goes (ftc_ros.run.timeline): the breakdown from hand-made marks, and the marks of
a real run of the graph."""

import signal

import numpy as np
from sensor_msgs.msg import JointState

from ftc_ros.run.timeline import (
    CONTROLLER_MARKS,
    PLANT_MARKS,
    Timeline,
    critical_path,
    load,
    ratio_budget,
    step_breakdown,
)

US = 1_000


def synthetic(steps: int = 50):
    """A plant and a controller alternating with known stretches (us): plant 10 between its marks,
    the state 30 on its way (from p_pub0), the controller 20 between its marks, the command 40 on its
    way (from c_pub0)."""
    plant = {k: [] for k in PLANT_MARKS}
    ctrl = {k: [] for k in CONTROLLER_MARKS}
    t = 0
    for _ in range(steps):
        for i, k in enumerate(PLANT_MARKS):
            plant[k].append(t + 10 * US * i)
        t = plant["p_pub0"][-1] + 30 * US
        for i, k in enumerate(CONTROLLER_MARKS):
            ctrl[k].append(t + 20 * US * i)
        t = ctrl["c_pub0"][-1] + 40 * US
    return {k: np.array(v) for k, v in plant.items()}, {k: np.array(v) for k, v in ctrl.items()}


def test_breakdown_of_known_stretches():
    plant, ctrl = synthetic()
    rows = {label: (median, mean) for label, median, mean, _ in step_breakdown(plant, ctrl, skip=5)}
    # a step: the plant's in -> pub0 (4 x 10), the state's hop (30), the controller's in -> pub0 (4 x 20),
    # the command's hop (40)
    assert rows["step period (a command in to the next)"] == (40 + 30 + 80 + 40, 40 + 30 + 80 + 40)
    assert rows["plant: p_in -> p_decoded"] == (10, 10)
    assert rows["controller: c_law -> c_pub0"] == (20, 20)
    assert rows["DDS: state, the plant's publish called -> the controller's callback"] == (30, 30)
    assert rows["DDS: command, the controller's publish called -> the plant's callback"] == (40, 40)


def test_the_critical_path_and_the_budget_of_a_ratio():
    path = critical_path(*synthetic(), skip=5)
    assert path == {"plant": 40, "state_hop": 30, "controller": 80, "command_hop": 40, "work": 120, "hops": 70}
    # 0.6x a round trip of 5,000/s (200 us): a step may take 333 us, 263 beside the 70 us of hops
    text = ratio_budget(path, 5000.0)
    assert "a step may take 333 us" in text and "leaves 263 us for the two nodes' work, against 120" in text


def test_off_by_default_and_saves_what_it_marked(tmp_path, monkeypatch):
    monkeypatch.delenv("FTC_ROS_TIMELINE", raising=False)
    off = Timeline("plant")
    off.mark("p_in")
    assert off.marks == {} and off.save() is None
    on = Timeline("plant", prefix=str(tmp_path / "tl"))
    for _ in range(3):
        on.mark("p_in")
    marks = load(on.save())
    assert list(marks) == ["p_in"] and len(marks["p_in"]) == 3 and np.all(np.diff(marks["p_in"]) >= 0)


def test_a_lockstep_run_marks_every_step(graph):
    """A real run with FTC_ROS_TIMELINE: each node writes its marks when it closes, one per step, and
    the breakdown's stretches add up to less than the step period they are part of."""
    prefix = graph.tmp / "tl"
    graph.env = {**graph.env, "FTC_ROS_TIMELINE": str(prefix)}
    graph.watch("/joint_states", JointState)
    ctrl, plant = graph.start_loop("ftsmc", duration=0.6, observers=1)
    assert plant.wait(timeout=120) == 0, graph.logs()
    ctrl.send_signal(signal.SIGINT)
    assert ctrl.wait(timeout=30) == 0, graph.logs()
    p, c = load(f"{prefix}_plant.npz"), load(f"{prefix}_controller.npz")
    assert len(p["p_stepped"]) == 600 and len(c["c_law"]) >= 600
    rows = {label: mean for label, _, mean, _ in step_breakdown(p, c, skip=50)}
    assert all(v > 0 for v in rows.values()), rows
    # the critical path, a command in to the next: the plant to its publish, the state's hop, the
    # controller to its publish, the command's hop; the means add up when every mark found its pair
    ends = PLANT_MARKS[1:5] + CONTROLLER_MARKS[1:5]
    path = [k for k in rows if k.startswith("DDS") or any(f"-> {m}" in k for m in ends)]
    assert len(path) == 10
    period = rows["step period (a command in to the next)"]
    assert abs(sum(rows[k] for k in path) - period) < 0.1 * period, rows


def test_the_publish_cost_rows_measure_each_reader_count(graph):
    """``bench ros``'s publish-cost table: real sinks in other processes on this graph's domain, one row
    per reader count, every figure a positive time (what they are is a benchmark's business, not a test's)."""
    from ftc_ros.cli.bench_ros import publish_cost_rows

    rows = publish_cost_rows(graph.domain, readers=(0, 1), count=200)
    body = [r for r in rows if r.startswith("| | ")]
    assert [r.split("|")[2].strip() for r in body] == ["0", "1"]
    assert all(float(cell) > 0 for r in body for cell in r.strip(" |").split("|")[1:]), body

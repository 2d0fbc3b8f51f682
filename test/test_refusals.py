"""Every bad input of the busy-machine review refused early: one line, exit 2, no traceback, nothing run."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

CLI = [sys.executable, "-m", "ftc_ros.cli"]


def run(*args, timeout=120, **kw):
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    return subprocess.run(list(args), capture_output=True, text=True, timeout=timeout, env=env, **kw)


def one_line_refusal(res, *words):
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr, res.stderr
    lines = [line for line in res.stderr.strip().splitlines() if not line.startswith("preparing")]
    assert len(lines) == 1, res.stderr
    for w in words:
        assert w in res.stderr, res.stderr


@pytest.mark.parametrize("override, words", [
    ("fault.onset:=abc", ("fault.onset", "must be a number")),
    ("fault.enabled:=2", ("fault.enabled", "true or false")),
    ("fault.onsett:=2", ("unknown parameter 'fault.onsett'", "did you mean fault.onset")),
])
def test_a_node_refuses_a_bad_command_line_parameter_before_it_starts(override, words, tmp_path):
    from ftc_ros.cli.graph import DomainLease, graph_env
    lease = DomainLease.reserve()
    try:
        res = subprocess.run([sys.executable, "-m", "ftc_ros.nodes.plant_node", "--ros-args", "--params-file",
                              "config/paper.yaml", "-p", override], capture_output=True, text=True, timeout=120,
                             env=graph_env(lease.domain), cwd=Path(__file__).resolve().parent.parent)
    finally:
        lease.release()
    one_line_refusal(res, *words)


@pytest.mark.parametrize("args, words", [
    (["--set", "fault.enabled='false'"], ("fault.enabled", "YAML boolean")),
    (["--set", "fault.enabled=maybe"], ("fault.enabled", "YAML boolean")),
    (["--ensemble", "-1"], ("--ensemble",)),
    (["--jobs", "0"], ("--jobs",)),
    (["--duration", "nan"], ("--duration",)),
    (["--plots", "/proc/x"], ("--plots /proc/x", "cannot write there")),
])
def test_simulate_refuses_before_simulating(args, words):
    res = run(*CLI, "simulate", "--law", "ftsmc", *args)
    one_line_refusal(res, *words)
    assert "[1/" not in res.stderr   # nothing was simulated


def test_a_study_checks_every_value_and_its_size_before_anything_runs(tmp_path):
    res = run(*CLI, "sweep", "--laws", "ftsmc", "--grid", "fault.onset=3,abc", "--out", str(tmp_path / "g"))
    one_line_refusal(res, "fault.onset = 'abc'")
    assert not (tmp_path / "g").exists()
    res = run(*CLI, "sweep", "--laws", "ftsmc", "--random", "fault.onset=uniform:2,3", "--runs", "1000000",
              "--out", str(tmp_path / "big"))
    one_line_refusal(res, "1,000,000 runs", "--yes")
    res = run(*CLI, "sweep", "--law", "ftsmc", "--param", "fault.enabled", "--values", "true,maybe")
    one_line_refusal(res, "fault.enabled = 'maybe'")


def test_resume_refuses_a_table_of_other_settings(tmp_path):
    out = tmp_path / "grid"
    first = run(*CLI, "sweep", "--laws", "ftsmc", "--grid", "fault.onset=0.05", "--duration", "0.1", "--out", str(out),
                timeout=300)
    assert first.returncode == 0, first.stderr
    again = run(*CLI, "sweep", "--laws", "ftsmc", "--grid", "fault.onset=0.05", "--duration", "0.2", "--out",
                str(out), timeout=300)
    one_line_refusal(again, "runs made with other settings", "duration 0.1 there, 0.2 now")
    same = run(*CLI, "sweep", "--laws", "ftsmc", "--grid", "fault.onset=0.05", "--duration", "0.1", "--out", str(out),
               timeout=300)
    assert same.returncode == 0 and "resuming: 1 runs already" in same.stderr, same.stderr


def test_a_bag_folder_is_read_through_its_metadata_and_a_symlink_loop_is_one_line(tmp_path):
    from ftc_ros.bag.reader import BagError, bag_files
    from ftc_ros.bag.writer import BagWriter
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/joint_states", "sensor_msgs/msg/JointState", [{}])
    w.close()
    assert bag_files(bag) == [bag / "bag_0.mcap"]
    shutil.copy(bag / "bag_0.mcap", bag / "bag_1.mcap")   # a file the metadata does not list
    with pytest.raises(BagError, match="bag_1.mcap is in the bag directory but not in its metadata.yaml"):
        bag_files(bag)
    res = run(*CLI, "report", str(bag))
    one_line_refusal(res, "not in its metadata.yaml")
    loop = tmp_path / "loop"
    loop.mkdir()
    os.symlink(loop / "x.mcap", loop / "x.mcap")   # a link to itself
    for command in ("report", "reindex"):
        res = run(*CLI, command, str(loop))
        assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr


def test_tune_keys_its_study_by_its_settings_and_stops_cleanly_on_ctrl_c(tmp_path):
    pytest.importorskip("optuna")
    out = tmp_path / "tuned.yaml"
    base = [*CLI, "tune", "--law", "ftsmc", "--duration", "0.2", "--out", str(out)]
    assert run(*base, "--trials", "1", timeout=300).returncode == 0
    other = run(*CLI, "tune", "--law", "ftsmc", "--duration", "0.1", "--out", str(out), "--trials", "1", timeout=300)
    assert other.returncode == 0 and "(0 trials already)" in other.stderr, other.stderr   # not the first study
    proc = subprocess.Popen([*base, "--trials", "1000"], stderr=subprocess.PIPE, text=True,
                            env={k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"})
    deadline = time.monotonic() + 300
    line = ""
    while "trial 1:" not in line and time.monotonic() < deadline:   # a trial of this run finished
        line = proc.stderr.readline()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "stopping after the current trial" in err and "Traceback" not in err
    import optuna
    storage = f"sqlite:///{out.with_suffix('.db')}"
    for summary in optuna.get_all_study_summaries(storage):
        study = optuna.load_study(study_name=summary.study_name, storage=storage)
        assert all(t.state != optuna.trial.TrialState.FAIL for t in study.trials)


def test_figures_of_a_run_that_ends_before_its_fault_have_no_onset_panels(tmp_path):
    from ftc_ros.results.figures import _onsets
    from ftc_ros.run.scenario import Scenario
    from ftc_ros.run.simulator import simulate
    run_ = simulate(Scenario.paper("ftsmc", duration=0.2))   # the fault is at 5 s
    assert run_.fault_onset == 5.0 and _onsets({"ftsmc": run_}) == []
    res = run(*CLI, "simulate", "--law", "ftsmc", "--duration", "0.2", "--plots", str(tmp_path), timeout=300)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "fig3_tracking_errors.png").is_file()

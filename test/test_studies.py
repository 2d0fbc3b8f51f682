"""Studies: study files refused before anything runs, seeded draws, tidy table with resume, a
diverging run as a row, and the same study on a real Dask scheduler and worker."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rosgraph import from_a_terminal, left_behind, marked_env

from ftc_ros.native import backend
from ftc_ros.studies.runner import read_table
from ftc_ros.studies.study import StudyError, load_study, parse_study, run_parameters

STUDY = """\
laws: [ftsmc, pftc_stsmc]
runs: 2
seed: 7
duration: 0.4
random:
  fault.onset: {uniform: [0.1, 0.3]}
  fault.joint: {choice: [joint1, joint3]}
  uncertainty.scale: {loguniform: [0.5, 2.0]}
  initial_error: {normal: [0.0, 0.01]}
"""


def write(tmp_path, text: str, name="study.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("body, line, words", [
    ("laws: [ftsmc]\nrandom:\n  fault.onsett: {uniform: [1, 2]}\n", 3, "did you mean fault.onset"),
    ("laws: [ftsmc]\nrandom:\n  fault.onset: {uniform: [2, 2]}\n", 3, "empty range"),
    ("laws: [ftsmc]\nrandom:\n  fault.onset: {gamma: [2, 3]}\n", 3, "unknown distribution 'gamma'"),
    ("laws: [ftsmc]\ngrid:\n  nn_stsmc.eta: []\n", 3, "non-empty list"),
    ("laws: [ftsmc, pid]\n", 1, "laws must be a list"),
    ("laws: [ftsmc]\nruns: 0\n", 2, "runs must be an integer >= 1"),
    ("laws: [ftsmc]\nrandom:\n  fault.bias.offset: {normal: [0, -1]}\n", 3, "sd > 0"),
    ("laws: [ftsmc]\nduration: 0\n", 2, "duration must be > 0"),
])
def test_a_bad_study_is_refused_with_its_line_before_anything_runs(tmp_path, body, line, words):
    path = write(tmp_path, body)
    with pytest.raises(StudyError) as err:
        load_study(path)
    assert f"{path}:{line}:" in str(err.value) and words in str(err.value)
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "sweep", "--study", str(path), "--out",
                          str(tmp_path / "out")], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and words in res.stderr and not (tmp_path / "out" / "runs.csv").exists()


def test_draws_are_seeded_and_study_names_resolve(tmp_path):
    a, b = load_study(write(tmp_path, STUDY)), load_study(write(tmp_path, STUDY, "b.yaml"))
    assert a.configurations() == b.configurations() and len(a.configurations()) == 4
    other = parse_study({**__import__("yaml").safe_load(STUDY), "seed": 8})
    assert other.configurations() != a.configurations()
    config = {"law": "ftsmc", "values": {"uncertainty.scale": 2.0, "initial_error": 0.01}}
    flat = run_parameters({"uncertainty.coulomb": [0.2, 0.3, 0.32], "uncertainty.viscous": [0.3],
                           "initial_positions": [0.0, 0.0, 0.0]}, config, 3)
    assert flat["uncertainty.coulomb"] == [0.4, 0.6, 0.64] and flat["uncertainty.viscous"] == [0.6, 0.6, 0.6]
    assert flat["initial_positions"] == [0.01, 0.01, 0.01] and flat["control_law"] == "ftsmc"


def sweep(*args, env=None, timeout=300):
    return subprocess.run([sys.executable, "-m", "ftc_ros.cli", "sweep", *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_a_study_writes_a_tidy_table_resumes_and_keeps_a_diverging_run_as_a_row(tmp_path):
    study = write(tmp_path, STUDY + "grid:\n  ftsmc.k1: [[80.0, 80.0, 110.0], [1.0e+12]]\n")
    out = tmp_path / "out"
    res = sweep("--study", str(study), "--out", str(out), "--jobs", "2")
    assert res.returncode == 0, res.stderr
    rows = read_table(out / "runs.csv")
    assert len(rows) == 2 * 2 * 2 and len({r["id"] for r in rows}) == 8
    assert {"mse.joint1", "peak.joint3", "max_torque", "diverged", "wall_time_s", "p.fault.onset"} <= set(rows[0])
    wild = [r for r in rows if r["law"] == "ftsmc" and "1000000000000" in str(r["p.ftsmc.k1"])]
    assert wild and all(r["diverged"] is True for r in wild)   # a row, not a crash of the study
    tame = [r for r in rows if r["law"] == "pftc_stsmc"]
    assert all(r["diverged"] is False for r in tame)
    assert (out / "study_mse_box.png").stat().st_size > 5000 and "| ftsmc | 4 |" in res.stdout
    again = sweep("--study", str(study), "--out", str(out), "--json")
    assert "resuming: 8 runs already" in again.stderr
    assert [r["id"] for r in json.loads(again.stdout)["runs"]] == [r["id"] for r in rows]   # nothing re-run


def test_the_same_study_runs_on_a_dask_cluster_with_identical_results(tmp_path):
    pytest.importorskip("distributed")
    dask = Path(sys.executable).parent / "dask"
    sched_file = tmp_path / "scheduler.json"
    env = dict(os.environ)
    procs = [subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", "0", "--dashboard-address",
                               ":0", "--scheduler-file", str(sched_file)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, env=env)]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists():
            assert time.monotonic() < deadline, "no dask scheduler"
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen([str(dask), "worker", "--scheduler-file", str(sched_file), "--nworkers", "1",
                                       "--nthreads", "1", "--no-dashboard"], stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, env=env))
        from distributed import Client
        with Client(address, timeout=30) as client:
            client.wait_for_workers(1, timeout=60)
            worker_pids = set(client.run(os.getpid).values())
        study = write(tmp_path, STUDY)
        remote = sweep("--study", str(study), "--out", str(tmp_path / "remote"), "--scheduler", address)
        assert remote.returncode == 0, remote.stderr
        local = sweep("--study", str(study), "--out", str(tmp_path / "local"))
        assert local.returncode == 0, local.stderr
        by_id = {r["id"]: r for r in read_table(tmp_path / "local" / "runs.csv")}
        rows = read_table(tmp_path / "remote" / "runs.csv")
        assert len(rows) == len(by_id) == 4
        for r in rows:
            assert int(r["worker"].rsplit(":", 1)[1]) in worker_pids   # computed on the cluster's worker
            for col in [c for c in r if c.startswith("mse")]:
                assert r[col] == by_id[r["id"]][col]                      # bit for bit as here
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)


def test_an_unreachable_scheduler_is_a_clear_error_within_seconds(tmp_path):
    res = sweep("--study", str(write(tmp_path, STUDY)), "--out", str(tmp_path / "o"), "--scheduler",
                "tcp://127.0.0.1:9", timeout=120)   # the deadline: it must not hang
    assert res.returncode == 2 and "no Dask scheduler at tcp://127.0.0.1:9" in res.stderr
    assert "Traceback" not in res.stderr


def test_a_scheduler_address_where_something_else_answers_is_a_clear_error(tmp_path):
    """An HTTP server on the port accepts the connection but never speaks Dask: one line, no hang."""
    import http.server
    import threading
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.SimpleHTTPRequestHandler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        res = sweep("--study", str(write(tmp_path, STUDY)), "--out", str(tmp_path / "o"), "--scheduler",
                    f"tcp://127.0.0.1:{server.server_address[1]}", timeout=120)
    finally:
        server.shutdown()
    assert res.returncode == 2 and "no Dask scheduler at" in res.stderr, res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) <= 2


def run_robot_over_ros(graph, robot: str, law: str):
    """A named robot with its parameter file, 1 s in lockstep on the real graph (fault at 0.3 s):
    the states by stamp, and ``simulate``'s run of the same configuration."""
    from sensor_msgs.msg import JointState

    from ftc_ros.arm.resources import example_robots_dir, share_dir
    from ftc_ros.params.files import load_params_file
    from ftc_ros.run.scenario import Scenario
    from ftc_ros.run.simulator import simulate
    if example_robots_dir() is None:
        pytest.skip("example-robot-data is not installed")
    params = share_dir() / "config" / f"{robot}.yaml"
    common = ("--params-file", str(params), "-p", "use_sim_time:=true")
    states = graph.watch("/joint_states", JointState)
    graph.start("trajectory_node", *common)
    graph.start("controller_node", *common, "-p", f"control_law:={law}")
    plant = graph.start("plant_node", "--params-file", str(params), "-p", "duration:=1.0", "-p",
                        "wait_for_subscribers:=2", "-p", "fault.onset:=0.3")   # the controller and this observer
    assert plant.wait(timeout=120) == 0, graph.logs()
    graph.wait_for(lambda: len({(m.header.stamp.sec, m.header.stamp.nanosec) for m in states}) >= 1001, 10)
    by_stamp = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec: m for m in states}
    flat = {**load_params_file(params), "control_law": law, "duration": 1.0, "fault.onset": 0.3}
    return by_stamp, simulate(Scenario.from_params(flat))


def test_a_six_joint_ur5_runs_over_ros_in_lockstep_bit_identical_to_simulate(graph):
    """Another robot through the same code: the UR5 of example-robot-data, by name, with its own
    parameter file, on the real graph."""
    import numpy as np

    from ftc_ros.results.tables import table2_markdown
    by_stamp, sim = run_robot_over_ros(graph, "ur5", "pftc_stsmc")
    assert list(by_stamp[0].name) == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                      "wrist_2_joint", "wrist_3_joint"]
    assert np.array_equal(np.array([by_stamp[k].position for k in sorted(by_stamp)]), sim.q)
    summary = sim.summary("simulate")
    assert len(summary["mse"]) == 6 and not summary["comparable_to_paper"]
    assert table2_markdown([summary]).count("| wrist_") == 3


def test_tune_writes_a_parameter_file_that_simulate_takes_unchanged_and_resumes(tmp_path):
    pytest.importorskip("optuna")
    out = tmp_path / "tuned.yaml"
    args = ["--law", "ftsmc", "--trials", "3", "--duration", "0.3", "--out", str(out)]
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "tune", *args], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    assert "(0 trials already)" in res.stderr and out.with_suffix(".db").is_file()
    from ftc_ros.params.files import load_params_file
    tuned = load_params_file(out)
    assert tuned["control_law"] == "ftsmc" and tuned["fault.enabled"] is True   # a complete parameter file
    sim = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--params-file", str(out), "--law",
                          "ftsmc", "--duration", "0.3", "--json"], capture_output=True, text=True, timeout=120)
    assert sim.returncode == 0, sim.stderr
    again = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "tune", *args], capture_output=True, text=True,
                           timeout=300)
    assert again.returncode == 0 and "(3 trials already)" in again.stderr
    bad = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "tune", "--law", "ftsmc", "--trials", "1", "--storage",
                          f"sqlite:///{tmp_path}/no/such/dir/x.db", "--duration", "0.1", "--out", str(out)],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "cannot open the Optuna storage" in bad.stderr


def test_ids_that_look_like_numbers_stay_ids(tmp_path):
    from ftc_ros.studies.runner import write_table
    rows = [{"id": "0012345678901234", "law": "ftsmc", "mse_sum": 1.5}, {"id": "8e93000000000000", "law": "x",
                                                                         "mse_sum": 2.0}]
    write_table(tmp_path / "t.csv", rows)
    assert read_table(tmp_path / "t.csv") == rows


def test_every_law_meets_the_same_draws(tmp_path):
    study = load_study(write(tmp_path, STUDY))
    by_law = {}
    for c in study.configurations():
        by_law.setdefault(c["law"], []).append(c["values"])
    assert by_law["ftsmc"] == by_law["pftc_stsmc"]   # common random numbers: paired comparisons


def test_a_panda_with_its_fingers_locked_runs_over_ros_bit_identical_to_simulate(graph):
    """The Franka Panda of example-robot-data by name: 7 revolute joints controlled, the two prismatic
    fingers (one a <mimic>) locked by the stated rule (arm/model.py), on the real graph in lockstep."""
    import numpy as np

    from ftc_ros.arm.model import RobotModel
    from ftc_ros.arm.resources import example_robots_dir, robot_urdf
    if example_robots_dir() is None:
        pytest.skip("example-robot-data is not installed")
    model = RobotModel(robot_urdf("panda"))
    assert model.n == 7 and model.locked_joints == ["panda_finger_joint1", "panda_finger_joint2"]
    by_stamp, sim = run_robot_over_ros(graph, "panda", "nn_stsmc")
    assert list(by_stamp[0].name) == model.joint_names
    assert np.array_equal(np.array([by_stamp[k].position for k in sorted(by_stamp)]), sim.q)
    assert np.all(np.isfinite(sim.q))


@pytest.mark.parametrize("robot", ["panda", "z1"])
def test_every_law_stays_finite_on_the_panda_and_the_z1_with_their_tuned_gains(robot):
    """The shipped parameter files (the tuner's gains): no law diverges over 8 s with the fault at 5 s."""
    from ftc_ros.arm.resources import example_robots_dir, robot_params_file
    from ftc_ros.params.files import load_params_file
    from ftc_ros.run.scenario import Scenario
    from ftc_ros.run.simulator import simulate
    if example_robots_dir() is None:
        pytest.skip("example-robot-data is not installed")
    base = load_params_file(robot_params_file(robot))
    for law in ("ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc"):
        verdict = simulate(Scenario.from_params({**base, "control_law": law, "duration": 8.0})).verdict()
        assert not verdict["diverged"], (robot, law, verdict)


#: Laws added after suite-v2: the robots' files of config/ stay as v1 and v2 read them (their run ids digest the
#: files' values), so these have no gains there; on another arm they are refused when chosen, never a crash.
NEWER_THAN_THE_ROBOT_FILES = {"pftc_stsmc_bl"}


@pytest.mark.parametrize("robot", ["ur5", "panda", "z1"])
def test_every_law_can_be_configured_from_a_robots_parameter_file(robot):
    """A robot's file carries gains of its joint count for each law whose defaults do not fit (a variant
    took the paper's 3-joint k); a law without them is refused when chosen, naming the gain."""
    from ftc_ros.arm.model import RobotModel
    from ftc_ros.arm.resources import example_robots_dir, robot_params_file, robot_urdf
    from ftc_ros.laws import LAWS
    from ftc_ros.params.files import load_params_file
    from ftc_ros.params.records import ControllerParams
    from ftc_ros.rules import ParamError
    if example_robots_dir() is None:
        pytest.skip("example-robot-data is not installed")
    model = RobotModel(robot_urdf(robot))
    flat = load_params_file(robot_params_file(robot))
    for law in LAWS:
        if law in NEWER_THAN_THE_ROBOT_FILES:
            with pytest.raises(ParamError, match=f"{law}.* must have {model.n} values"):
                ControllerParams.build({**flat, "control_law": law}, model.joint_names)
        else:
            ControllerParams.build({**flat, "control_law": law}, model.joint_names)


def test_a_study_takes_the_scenario_options_of_the_command_line(tmp_path):
    """``sweep --random``: --control-period, --engine and --event reach every run (they were once
    accepted and dropped); --engine goes into the runs' settings, so into their ids."""
    common = ["--random", "fault.onset=uniform:0.1,0.2", "--runs", "2", "--laws", "ftsmc", "--duration", "0.3",
              "--jobs", "1", "--json"]
    res = sweep(*common, "--control-period", "0.002", "--engine", "pinocchio", "--event",
                "0.25:/plant:fault.enabled=false", "--out", str(tmp_path / "a"))
    assert res.returncode == 0, res.stderr
    rows = json.loads(res.stdout)["runs"]
    assert [r["control_period"] for r in rows] == [0.002, 0.002]
    assert all("0.25:/plant:fault.enabled=false" in r["events"] for r in rows)
    plain = json.loads(sweep(*common, "--out", str(tmp_path / "b")).stdout)["runs"]
    assert all(a["mse.joint1"] != b["mse.joint1"] for a, b in zip(rows, plain))   # the runs changed, not a label
    if backend() == "native":
        other = json.loads(sweep(*common, "--engine", "serial", "--out", str(tmp_path / "c")).stdout)["runs"]
        assert {r["id"] for r in other}.isdisjoint({r["id"] for r in plain})
    assert "--ensemble" in sweep("--ensemble", "2", *common, "--out", str(tmp_path / "d")).stderr


def test_ctrl_c_stops_a_pooled_study_at_once_and_keeps_its_finished_rows(tmp_path):
    """SIGINT to ``sweep --jobs 2``: the queued batches are cancelled and the workers terminated (the
    pool's own exit would first run every batch queued: minutes of work here), exit 130 in one line,
    no worker left, the rows of the batches done before it kept."""
    study = write(tmp_path, "laws: [ftsmc]\nruns: 1000\nseed: 3\nduration: 10\nrandom:\n"
                            "  fault.onset: {uniform: [1, 4]}\n")
    out = tmp_path / "out"
    env, marker = marked_env()
    proc = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "sweep", "--study", str(study), "--out", str(out),
                             "--jobs", "2"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=from_a_terminal)

    def rows() -> int:
        try:
            return len(read_table(out / "runs.csv"))
        except (OSError, ValueError):   # a line being written
            return 0
    deadline = time.monotonic() + 600
    while rows() == 0 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    done = rows()
    assert proc.poll() is None and 0 < done < 1000, "no batch finished, or the study ended before the signal"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)   # what was queued would take minutes more
    assert proc.returncode == 130 and err.rstrip().endswith("ftc-ros sweep: interrupted"), err[-2000:]
    assert "Traceback" not in err and done <= rows() < 1000
    assert left_behind(marker) == []   # no worker


def test_tune_with_a_seed_gives_the_same_best_gains_twice(tmp_path):
    """--seed seeds the sampler too: two new studies with the same seed and budget find the same gains."""
    pytest.importorskip("optuna")
    from ftc_ros.params.files import load_params_file
    found = []
    for name, seed in (("a", 7), ("b", 7), ("c", 8)):
        out = tmp_path / f"{name}.yaml"
        res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "tune", "--law", "ftsmc", "--trials", "4", "--seed",
                              str(seed), "--duration", "0.2", "--out", str(out)], capture_output=True, text=True,
                             timeout=300)
        assert res.returncode == 0, res.stderr
        assert f"# Sampler: TPE seeded {seed}; budget: 4 trials" in out.read_text()
        found.append({k: v for k, v in load_params_file(out).items() if k.startswith("ftsmc.")})
    assert found[0] == found[1] and found[0] != found[2]


def test_tune_writes_no_set_when_every_trial_failed_every_scenario(tmp_path):
    """The Panda's pd_gravity at 0.1-10x the TX60L's gains failed all 40 trials, and its 'tuned' file was trial
    0, the defaults: a set no trial could make work is not written, and the command exits 3."""
    pytest.importorskip("optuna")
    out = tmp_path / "x.yaml"
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "tune", "--law", "pd_gravity", "--trials", "2",
                          "--duration", "0.3", "--set", "fault.onset=0.0", "--set", "fault.bias.amplitude=1e7",
                          "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 3, res.stderr[-2000:]
    assert "every scenario failed in all 2 trials" in res.stderr and not out.exists()


def test_tune_on_the_training_suite_under_its_protocol(tmp_path):
    """--training: the scenarios the benchmark never scores, under suite-v3's protocol (duration, limits)."""
    pytest.importorskip("optuna")
    from ftc_ros.arm.resources import share_dir
    from ftc_ros.studies.tuning import training_set
    training = share_dir() / "benchmark" / "suite-v3" / "training"
    flats, protocol = training_set(training, "ftsmc", 1)
    assert protocol.suite == "suite-v3" and len(flats) >= 5 and all(f["duration"] == 10.0 for f in flats)
    assert len({f["trajectory.omega"] for f in flats}) >= 4   # other references than Eq. 45's
    out = tmp_path / "t.yaml"
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "tune", "--law", "ftsmc", "--trials", "2",
                          "--training", str(training), "--draws", "1", "--out", str(out)], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    assert "over 5 scenario(s)" in res.stderr and "ftsmc-training-" in res.stderr


@pytest.mark.parametrize("robot", ["ur5", "panda"])
def test_each_robots_training_suite_is_its_own_and_never_scored(robot):
    """training/<robot>: the robot's own training scenarios under suite-v3's protocol, none of them a scored
    scenario (other references, onsets and faulty joints than the suite's scenario of that robot)."""
    from ftc_ros.arm.resources import share_dir
    from ftc_ros.studies.benchmark import load_suite
    from ftc_ros.studies.tuning import training_set
    suite = share_dir() / "benchmark" / "suite-v3"
    flats, protocol = training_set(suite / "training" / robot, "computed_torque", 1)
    assert protocol.suite == "suite-v3" and len(flats) >= 3
    assert {f["robot_description_file"] for f in flats} == {robot}
    scored = next(s for s in load_suite(suite, 1, None) if s.robot == robot)
    assert all(f["trajectory.omega"] != scored.base["trajectory.omega"] for f in flats)
    assert len({f["fault.joint"] for f in flats}) >= 3

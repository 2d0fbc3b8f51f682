"""The FTC benchmark (studies/benchmark.py, ``ftc-ros benchmark``): the suite loads and is checked,
every law meets the same draws, cells carry bootstrap intervals, the ranking follows its rule."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from ftc_ros.studies.benchmark import bootstrap_ci, default_suite, load_suite, run_benchmark

SCENARIOS = {
    "a_fault.yaml": """name: fault
description: the paper's fault early
study:
  seed: 7
  duration: 0.6
  set: {fault.onset: 0.2}
  random:
    fault.bias.amplitude: {uniform: [60.0, 100.0]}
""",
    "b_locked.yaml": """name: locked
description: joint 3 locked early
score_exclude: [joint3]
study:
  seed: 8
  duration: 0.6
  set: {fault.kind: locked, fault.joint: joint3}
  random:
    fault.onset: {uniform: [0.1, 0.3]}
""",
}


def write_suite(tmp_path):
    for name, text in SCENARIOS.items():
        (tmp_path / name).write_text(text)
    return tmp_path


def test_the_packaged_suite_has_its_scenarios_and_every_file_checks():
    suite = load_suite(default_suite(), draws=2, duration=None)
    names = [s.name for s in suite]
    assert len(names) >= 10 and len(set(names)) == len(names)
    assert {"paper", "tx60l_limits", "encoder_noise_1e-4", "encoder_noise_1e-3", "state_delay_2ms", "locked_joint",
            "ur5", "panda"} <= set(names)
    locked = next(s for s in suite if s.name == "locked_joint")
    assert locked.scored == ["joint1", "joint2"]


def test_every_law_meets_the_same_draws_and_the_cells_have_the_contract_shape(tmp_path, capsys):
    suite = load_suite(write_suite(tmp_path), draws=3, duration=None)
    result = run_benchmark(suite, ["ftsmc", "computed_torque"], jobs=1, table=tmp_path / "runs.csv")
    by = {}
    for r in result["runs"]:
        by.setdefault((r["scenario"], r["k"]), []).append({k: v for k, v in r.items() if k.startswith("p.")})
    assert all(v[0] == v[1] for v in by.values()) and len(by) == 6   # common random numbers, 3 draws x 2
    assert {(c["law"], c["scenario"]) for c in result["cells"]} == {(law, s) for law in ("ftsmc", "computed_torque")
                                                                   for s in ("fault", "locked")}
    for c in result["cells"]:
        mse = c["metrics"]["mse"]
        assert c["n"] == 3 and mse["ci95"][0] <= mse["mean"] <= mse["ci95"][1]
        assert c["metrics"]["diverged_rate"] == 0.0
    locked = [r for r in result["runs"] if r["scenario"] == "locked"]
    assert all(r["mse"] > 0 for r in locked)
    assert set(result["ranking"]["per_scenario"]) == {"fault", "locked"}
    json.dumps(result)   # strict JSON-able
    again = run_benchmark(load_suite(tmp_path, draws=3, duration=None), ["ftsmc", "computed_torque"], jobs=1,
                          table=tmp_path / "runs.csv")   # resumed from the table: nothing runs again
    assert [c["metrics"]["mse"]["mean"] for c in again["cells"]] == [c["metrics"]["mse"]["mean"]
                                                                    for c in result["cells"]]
    assert "resuming: 12 of 12 runs already in" in capsys.readouterr().err


def test_the_bootstrap_interval_holds_the_mean_and_narrows_with_more_runs():
    rng = np.random.default_rng(0)
    small, large = rng.normal(1.0, 0.2, 10), rng.normal(1.0, 0.2, 400)
    lo, hi = bootstrap_ci(small)
    assert lo < small.mean() < hi
    lo2, hi2 = bootstrap_ci(large)
    assert hi2 - lo2 < (hi - lo) / 3


def test_the_command_writes_a_leaderboard_and_refuses_a_bad_suite(tmp_path):
    (tmp_path / "suite").mkdir()
    suite = write_suite(tmp_path / "suite")
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "benchmark", "--suite", str(suite), "--laws", "ftsmc",
                          "--draws", "2", "--out", str(out), "--json", "--jobs", "1"], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["suite"] == "suite" and len(data["cells"]) == 2 and "runs" not in data
    board = (out / "leaderboard.md").read_text()
    assert "## fault" in board and "## locked" in board and "| 1 | `ftsmc` |" in board
    assert (out / "runs.csv").is_file() and (out / "ranks.png").is_file() and (out / "mse.png").is_file()
    (suite / "c_bad.yaml").write_text("name: bad\nstudy: {set: {fault.onsett: 1.0}}\n")
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "benchmark", "--suite", str(suite), "--draws", "1",
                          "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "c_bad.yaml" in res.stderr and "did you mean fault.onset" in res.stderr


def test_a_law_that_cannot_be_configured_is_refused_not_diverged():
    from ftc_ros.studies.benchmark import cell
    rows = [{"refused": True, "diverged": False, "mse": None}] * 2 + [
        {"refused": False, "diverged": False, "mse": 1.0}, {"refused": False, "diverged": True, "mse": 5.0}]
    c = cell(rows)
    assert c["n"] == 4 and c["refused"] == 2 and c["diverged_rate"] == 0.5 and c["mse"]["mean"] == 1.0   # n: every draw
    assert c["failures"]["count"] == 1   # a row without "failed" (an older table): its divergence


def test_the_engine_option_reaches_every_run_and_its_id(tmp_path):
    """``--engine serial`` (the batched engine of studies that want speed) goes into every scenario's
    parameters, so into the runs' ids too: a resumed table never mixes two engines' runs."""
    from ftc_ros.native import backend
    from ftc_ros.studies.benchmark import batch_metrics, run_id

    suite = write_suite(tmp_path)
    plain, serial = load_suite(suite, 2, 0.2), load_suite(suite, 2, 0.2, "serial")
    assert all(s.base.get("engine") in (None, "pinocchio") for s in plain)
    assert all(s.base["engine"] == "serial" for s in serial)
    serial[0].study.laws = ["ftsmc"]
    configs = serial[0].study.configurations()
    assert {run_id(c, serial[0].base) for c in configs}.isdisjoint({run_id(c, plain[0].base) for c in configs})
    if backend() == "native":
        rows = batch_metrics(serial[0].base, configs, serial[0].scored)
        assert all(not r["diverged"] and not r["refused"] for r in rows)

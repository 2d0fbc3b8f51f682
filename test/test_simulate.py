"""The paper's scenario in one process: boundedness under the fault, determinism, JSON shape."""

import json
import subprocess
import sys

import numpy as np
import pytest

from ftc_ros.cli.core_commands import run_many
from ftc_ros.laws import LAWS
from ftc_ros.params.files import load_params_file
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate


@pytest.fixture(scope="module")
def paper_runs():
    """All four laws over the full 20 s paper scenario (two processes)."""
    sets = [dict(load_params_file(), control_law=name) for name in LAWS]
    return dict(zip(LAWS, run_many(sets, jobs=2)))


@pytest.mark.parametrize("name", LAWS)
def test_no_law_diverges_under_the_paper_fault(paper_runs, name):
    r = paper_runs[name]
    assert r.samples == 20001 and r.t[0] == 0.0 and r.t[-1] == 20.0
    assert np.all(np.isfinite(r.q)) and np.all(np.isfinite(r.tau_cmd))
    assert np.abs(r.e).max() < 2.0  # bounded (rad); no runaway
    late = np.abs(r.e[r.t >= 15]).max()
    assert late < 2.0 * np.abs(r.e[(r.t >= 5) & (r.t < 15)]).max()  # not growing period to period


def test_fault_makes_a_difference(paper_runs):
    r = paper_runs["ftsmc"]
    before = r.t < 5
    assert np.all(r.tau_delivered[before] == r.tau_cmd[before])
    assert np.abs(r.tau_delivered[~before, 1] - r.tau_cmd[~before, 1]).max() > 40


def test_simulate_is_bit_identical():
    sc = dict(load_params_file(), control_law="aftc_stsmc", duration=6.0)
    a, b = simulate(Scenario.from_params(sc)), simulate(Scenario.from_params(sc))
    assert np.array_equal(a.q, b.q) and np.array_equal(a.tau_cmd, b.tau_cmd)
    assert a.metrics() == b.metrics()


def test_cli_json_has_the_contract_shape():
    out = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--law", "nn_stsmc", "pftc_stsmc",
                          "--json", "--duration", "0.5"], capture_output=True, text=True, timeout=120, check=True)
    doc = json.loads(out.stdout)
    assert [r["control_law"] for r in doc["runs"]] == ["nn_stsmc", "pftc_stsmc"]
    for run in doc["runs"]:
        assert run["source"] == "simulate" and run["duration_s"] == 0.5 and run["samples"] == 501
        assert set(run["mse"]) == {"joint1", "joint2", "joint3"}
        assert all(isinstance(v, float) and v >= 0 for v in run["mse"].values())


def test_cli_refuses_unknown_law_and_bad_override():
    out = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--law", "pid"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "valid laws" in out.stderr
    out = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--law", "ftsmc", "--duration", "0.1",
                          "--set", "fault.rho.offset=1.2"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "lock-in-place" in out.stderr


def test_error_correlation_by_hand():
    from ftc_ros.run.series import error_correlation
    t = np.linspace(0, 1, 50)
    together = np.stack([np.sin(t), 2 * np.sin(t), 0.5 * np.sin(t)], axis=1)
    assert error_correlation(together) == pytest.approx(1.0)
    opposed = np.stack([np.sin(t), -np.sin(t)], axis=1)
    assert error_correlation(opposed) == pytest.approx(-1.0)

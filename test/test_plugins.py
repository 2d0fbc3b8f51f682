"""Laws added from outside: an example package installed into a temporary path, found through the
``ftc_ros.laws`` entry points by ``simulate`` and by the controller node on a real graph."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "ftc_ros_example_law"


def with_path(path: Path, env: dict | None = None) -> dict:
    env = dict(os.environ if env is None else env)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(path), env.get("PYTHONPATH", "")) if p)
    return env


@pytest.fixture(scope="module")
def plugin(tmp_path_factory) -> Path:
    """The example law package, pip-installed into a fresh directory (its own dist-info and entry point)."""
    target = tmp_path_factory.mktemp("plugin")
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                    "--target", str(target), str(EXAMPLE)], check=True, capture_output=True, timeout=300)
    assert (target / "ftc_ros_example_law").is_dir()
    return target


def simulate_json(env, *args):
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--json", *args], capture_output=True,
                         text=True, timeout=120, env=env)
    return res, (json.loads(res.stdout) if res.returncode == 0 else None)


def test_the_law_is_unknown_without_the_plugin():
    res, _ = simulate_json(None, "--law", "ctc_pd", "--duration", "0.01")
    assert res.returncode == 2 and "unknown control law(s) ['ctc_pd']" in res.stderr


def test_simulate_runs_the_plugin_law(plugin):
    res, out = simulate_json(with_path(plugin), "--law", "ctc_pd", "--duration", "0.5", "--set", "ctc_pd.kp=[900.0]")
    assert res.returncode == 0, res.stderr
    run = out["runs"][0]
    assert run["control_law"] == "ctc_pd" and run["samples"] == 501 and not run["comparable_to_paper"]
    assert "ctc_pd is not one of the paper's four laws" in run["paper_differences"]
    assert out["provenance"]["overrides"] == {"ctc_pd.kp": [900.0]}


def test_the_plugins_own_test_template_passes(plugin):
    res = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(EXAMPLE / "tests")],
                         capture_output=True, text=True, timeout=300, env=with_path(plugin), cwd=plugin)
    assert res.returncode == 0, res.stdout[-3000:]


def test_a_broken_plugin_is_reported_and_left_out(tmp_path):
    info = tmp_path / "broken_law-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-law\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[ftc_ros.laws]\nbroken = no_such_module:Law\nwrong = json:JSONDecoder\n")
    res, out = simulate_json(with_path(tmp_path), "--law", "ftsmc", "--duration", "0.01")
    assert res.returncode == 0 and out["runs"][0]["control_law"] == "ftsmc"
    assert "law plugin broken (no_such_module:Law) ignored: ModuleNotFoundError" in res.stderr
    assert "law plugin wrong (json:JSONDecoder) ignored: not a subclass of ftc_ros.laws.ControlLaw" in res.stderr


def test_the_controller_node_runs_the_plugin_law_in_lockstep_like_simulate(graph, plugin):
    from test_ros_graph import reference_by_stamp, run_lockstep

    from ftc_ros.nodes.common import from_stamp
    from ftc_ros.run.series import mse
    graph.env = with_path(plugin, graph.env)
    states = run_lockstep(graph, "ctc_pd", 0.5)
    _, out = simulate_json(with_path(plugin), "--law", "ctc_pd", "--duration", "0.5")
    q = np.array([m.position for m in states])
    assert len(states) == out["runs"][0]["samples"] == 501 and np.all(np.isfinite(q))
    ref = reference_by_stamp(graph.refs)
    q_ref = np.array([ref[from_stamp(m.header.stamp)] for m in states])
    assert np.allclose(mse(q_ref - q), list(out["runs"][0]["mse"].values()), rtol=1e-9, atol=0)

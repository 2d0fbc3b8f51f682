"""Results people can trust: refused unknown names, honest comparisons, provenance, spread, help."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml
from sensor_msgs.msg import JointState

from ftc_ros.bag.reader import read_run
from ftc_ros.cli import main
from ftc_ros.params.files import load_params_file
from ftc_ros.params.paper import paper_differences
from ftc_ros.params.schema import check_known, known_parameters, node_params
from ftc_ros.results.ensemble import perturbed_params, spread
from ftc_ros.results.figures import _panel_order
from ftc_ros.results.tables import table2_markdown
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.jsonio import dumps


@pytest.mark.parametrize("bad, hint", [("fault.onsett", "fault.onset"), ("nn_stsmc.etaa", "nn_stsmc.eta"),
                                       ("foo", None)])
def test_an_unknown_set_is_refused_with_the_closest_names(capsys, bad, hint):
    assert main(["simulate", "--law", "ftsmc", "--duration", "0.01", "--set", f"{bad}=1"]) == 2
    err = capsys.readouterr().err
    assert f"unknown parameter {bad!r}" in err
    assert (f"did you mean {hint}" in err) if hint else "did you mean" not in err


def test_every_declared_parameter_is_known_and_described():
    names = known_parameters()
    assert {"fault.onset", "nn_stsmc.eta", "trajectory.omega", "mode", "use_sim_time"} <= names
    check_known(["fault.rho.amplitude", "aftc_stsmc.e_floor"])
    for node in ("plant", "controller", "trajectory"):
        for name, line in node_params(node).docs().items():
            assert line and not line.startswith(";"), (node, name)   # a meaning before the rule
            d = node_params(node).describe(name)
            assert d["doc"] and d["allowed"] and d["type"] in ("double", "integer", "string", "bool", "double array",
                                                              "string array", "integer array"), d


def test_only_the_papers_scenario_is_compared_with_the_paper():
    flat = load_params_file()
    assert paper_differences("nn_stsmc", flat, 20.0) == []
    assert paper_differences("nn_stsmc", {**flat, "nn_stsmc.k": [80.0, 80.0, 110.0]}, 20.0) == []
    assert paper_differences("nn_stsmc", {**flat, "nn_stsmc.alpha": [0.5]}, 20.0) == []   # broadcast = same
    why = paper_differences("nn_stsmc", {**flat, "fault.enabled": False}, 20.0)
    assert why == ["fault.enabled = False (paper: True)"]
    assert "3 s sampled (paper: 20 s)" in paper_differences("ftsmc", flat, 3.0)
    switched = paper_differences("ftsmc", flat, 20.0, [{"t": 1.0, "node": "/controller", "name": "control_law",
                                                        "value": "nn_stsmc"}])
    assert switched and "control_law" in switched[0]


def test_a_run_shorter_than_the_onset_says_n_a_and_null():
    run = simulate(Scenario.paper("ftsmc", duration=0.05)).summary("simulate")
    assert math.isnan(run["peak_abs_error_after_onset"]["joint1"])
    assert json.loads(dumps(run))["peak_abs_error_after_onset"]["joint1"] is None
    from ftc_ros.results.tables import metrics_markdown
    assert "n/a" in metrics_markdown([run]) and not run["comparable_to_paper"]
    assert "not compared" in table2_markdown([run]) and "0.05 s sampled" in table2_markdown([run])


def test_simulate_json_carries_its_provenance():
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--law", "ftsmc", "--duration", "0.02",
                          "--set", "fault.onset=2", "--json"], capture_output=True, text=True, timeout=120, check=True)
    prov = json.loads(res.stdout)["provenance"]
    assert prov["command"].startswith("ftc-ros simulate") and "--set fault.onset=2" in prov["command"]
    assert prov["overrides"] == {"fault.onset": 2} and len(prov["urdf_sha256"]) == 64
    assert prov["package_version"] and prov["started"].endswith("Z")


def test_the_ensemble_is_seeded_and_flags_a_spread_beyond_the_printed_digits():
    flat = load_params_file()
    a, b = perturbed_params(flat, 3, 3), perturbed_params(flat, 3, 3)
    assert a == b and len({tuple(p["initial_positions"]) for p in a}) == 3
    assert all(0 < abs(v) < 1e-12 for p in a for v in p["initial_positions"])
    tight = spread([{"j": 1.0}, {"j": 1.0 + 1e-9}, {"j": 1.0 - 1e-9}])
    loose = spread([{"j": 1.0}, {"j": 1.1}, {"j": 0.9}])
    assert not tight["shown"] and loose["shown"] and loose["std"]["j"] == pytest.approx(0.1)
    loose["mean"] = {"joint1": 1.0}
    summary = {"control_law": "aftc_stsmc", "mse": {"joint1": 1.0}, "comparable_to_paper": True,
               "ensemble": {**loose, "mean": {"joint1": 1.0}, "std": {"joint1": 0.1}}}
    assert "± 1.0e-01" in table2_markdown([summary]) and "over 3 in-process runs" in table2_markdown([summary])


def test_figure_4_has_the_papers_laws_first_in_table_2s_order():
    class R:
        def __init__(self, law):
            self.law = law
    runs = {k: R(k) for k in ("nn_stsmc", "aftc_stsmc", "ftsmc", "my_law", "pftc_stsmc")}
    assert _panel_order(runs) == ["ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc", "my_law"]


def test_figures_come_as_png_pdf_and_svg_with_events_marked(tmp_path):
    from ftc_ros.results.figures import write_figures
    sim = simulate(Scenario.paper("nn_stsmc", duration=0.6, **{"fault.onset": 0.2}), switches=[(0.4, "ftsmc")])
    assert sim.title == "nn_stsmc -> ftsmc at 0.4 s" and sim.summary("simulate")["events"][0]["value"] == "ftsmc"
    paths = write_figures({"nn_stsmc": sim}, tmp_path)
    for png in paths:
        for ext in ("png", "pdf", "svg"):
            assert png.with_suffix("." + ext).stat().st_size > 5000
    import matplotlib.image
    assert matplotlib.image.imread(paths[0]).shape[1] >= 3000   # 300 dpi


def test_node_help_lists_meaning_unit_range_read_only_and_default():
    res = subprocess.run([sys.executable, "-m", "ftc_ros.nodes.plant_node", "--help"], capture_output=True,
                         text=True, timeout=60, check=True)
    out = res.stdout
    assert out.startswith("plant_node: the simulated arm") and "plant_node: plant_node" not in out and "``" not in out
    assert "  fault.onset = 5.0\n      time t_f from which the fault acts (Eq. 55) [s]; a finite number" in out
    assert "control period: the command is held over it [s]; a finite number > 0" in out and "; read-only" in out


def test_param_describe_offline_and_unknown(capsys):
    assert main(["param", "describe", "/controller", "nn_stsmc.eta", "--offline"]) == 0
    out = capsys.readouterr().out
    assert "Parameter name: nn_stsmc.eta" in out and "Default: 0.01" in out and "Read only: false" in out
    assert main(["param", "describe", "/plant", "fault.onsett", "--offline"]) == 2
    assert "did you mean fault.onset" in capsys.readouterr().err


def test_integers_for_doubles_and_run_time_changes_are_recorded(graph, tmp_path):
    """`-p fault.onset:=6` and `ros2 param set ... fault.onset 7` (integers) are taken as doubles; law
    switches and fault changes go into the bag's /parameter_events and the report marks them."""
    states = graph.watch("/joint_states", JointState)
    bag = tmp_path / "bag"
    ready = tmp_path / "recorder.ready"   # as the experiment does: the plant starts once the recorder sees them
    rec = graph.start("recorder_node", "-p", f"output:={bag}", "-p", f"ready_file:={ready}", "-p",
                      "ready_topics:=[/joint_commands, /reference]")
    graph.start("trajectory_node", "-p", "use_sim_time:=true")
    graph.start("controller_node", "-p", "use_sim_time:=true", "-p", "control_law:=nn_stsmc")
    graph.wait_for(ready.exists, 60, "the recorder to see the controller and the trajectory")
    graph.start("plant_node", "-p", "duration:=0.0", "-p", "wait_for_subscribers:=3", "-p", "fault.onset:=6")
    graph.wait_for(lambda: len(states) > 200, 60, "the loop to run")
    stored = lambda: "stored the parameters of /controller" in rec.log_path.read_text()  # noqa: E731
    graph.wait_for(stored, 30, "the recorder to store the run's parameters")
    assert graph.get_param("/plant", "fault.onset") == 6.0
    assert all(r.successful for r in graph.set_params("/plant", fault__onset=7)), "an integer for a double"
    assert graph.get_param("/plant", "fault.onset") == 7.0
    n = len(states)
    assert graph.set_params("/controller", control_law="aftc_stsmc")[0].successful
    graph.wait_for(lambda: len(states) > n + 300, 60, "more of the run")
    res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "param", "describe", "/plant", "fault.onset"],
                         capture_output=True, text=True, timeout=60, env=graph.env)
    assert "Type: Double" in res.stdout and "Eq. 55" in res.stdout, res.stdout + res.stderr
    rec.send_signal(2)
    assert rec.wait(timeout=30) == 0
    run = read_run(bag)
    names = [(e["node"], e["name"], e["value"]) for e in run.events]
    assert ("/plant", "fault.onset", 7.0) in names and ("/controller", "control_law", "aftc_stsmc") in names
    switch = next(e for e in run.events if e["name"] == "control_law")
    assert 0.2 < switch["t"] < run.t[-1] and run.title == f"nn_stsmc -> aftc_stsmc at {switch['t']:.1f} s"
    summary = run.summary()
    assert not summary["comparable_to_paper"] and summary["title"] == run.title
    assert yaml.safe_load(run.metadata["ftc_ros"]["provenance"])["command"].startswith("recorder_node")
    out = tmp_path / "report"
    assert main(["report", str(bag), "--plots", str(out)]) == 0
    report = (out / "report.md").read_text()
    assert f"**{run.title}**" in report and "`/controller` `control_law` = `'aftc_stsmc'`" in report
    assert np.isfinite(summary["mse"]["joint1"])


def test_every_command_and_flag_has_help():
    import argparse

    from ftc_ros.cli import build_parser
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        assert parser.description, name
        for action in parser._actions:
            assert action.help or action.dest == "help", (name, action.dest)


@pytest.mark.parametrize("name, value", [("actuator.saturate", True), ("sensor.enabled", True),
                                         ("link.state_delay_periods", 2), ("link.command_drop", 0.01),
                                         ("robot_description_file", "ur5")])
def test_a_run_beyond_the_papers_world_is_not_compared(name, value):
    why = paper_differences("nn_stsmc", {**load_params_file(), name: value}, 20.0)
    assert len(why) == 1 and name in why[0]

"""The README's hand-started graph ends as the experiment's does: when the plant's run is done the
recorder finishes a complete bag by itself and exits 0; the controller and the trajectory say so once
and stay up for the next run."""

from pathlib import Path

from ftc_ros.bag.reader import read_run


def test_the_recorder_finishes_its_bag_when_the_run_is_done_and_the_others_stay(graph, tmp_path):
    bag = tmp_path / "bag"
    rec = graph.start("recorder_node", "-p", "use_sim_time:=true", "-p", f"output:={bag}")
    ctrl, plant = graph.start_loop("nn_stsmc", observers=1, duration=0.5)
    assert plant.wait(timeout=120) == 0, graph.logs()
    assert rec.wait(timeout=60) == 0, graph.logs()   # by itself: nobody stopped it
    assert (bag / "metadata.yaml").is_file()
    run = read_run(bag)   # complete: read_run refuses a lockstep bag with a hole
    assert run.samples == 501 and run.t[-1] == 0.5
    assert "the plant's run is done: finishing the bag" in Path(rec.log_path).read_text()
    trajectory = next(p for name, p in graph.procs.items() if name.startswith("trajectory_node"))
    for node in (ctrl, trajectory):
        graph.wait_for(lambda node=node: "the plant's run is done" in Path(node.log_path).read_text(), 30,
                       "the node to say the run is done")
        assert node.poll() is None   # still up for the next run
        assert Path(node.log_path).read_text().count("the plant's run is done") == 1


def test_param_set_sent_before_the_node_exists_succeeds_once_it_is_discovered(graph):
    """``ftc-ros param set`` waits for the node's services within its --timeout (it never says "Node not
    found" while the node is coming up)."""
    import subprocess
    import sys
    cmd = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli", "param", "set", "/controller", "switch_blend_time",
                            "0.25", "--timeout", "120"], env=graph.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    graph.start("controller_node", "-p", "use_sim_time:=true")   # after the command, which is already waiting
    out, err = cmd.communicate(timeout=180)
    assert cmd.returncode == 0 and out.strip() == "Set parameter successful", (out, err)
    assert graph.get_param("/controller", "switch_blend_time") == 0.25

"""``ftc-ros experiment [--laws ...] [--out DIR] [--duration S]``: the paper's experiment over ROS.

Our replacement for ``ros2 launch``: for each law it starts recorder, trajectory, controller and
plant as separate processes (as ``ros2 run`` would), the plant in lockstep and gated on its
subscribers so the recorder has the run from its first sample; waits for the plant to finish;
stops the others cleanly (SIGINT: the recorder finishes its file); then reports from the bags.
A child that dies makes the run stop with its log and a non-zero exit, with no process left.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import yaml

from .. import jsonio, provenance
from ..bag.reader import read_run
from ..laws import LAWS
from ..report import write_report
from ..resources import default_params_file, default_urdf, robot_params_file, robot_urdf
from ..scenario import load_params_file
from ..tables import table2_markdown
from .core_commands import add_ensembles, add_robot_option
from .overrides import parse_overrides
from .procs import graph_env, start_node, stop

DOMAIN_DEFAULT = 42


class ChildFailed(RuntimeError):
    """A node process ended before its time."""


def _tail(path: Path, lines: int = 15) -> str:
    return "\n".join(path.read_text(errors="replace").splitlines()[-lines:]) if path.exists() else ""


def run_law(law: str, out: Path, duration: float, params_file: Path, env: dict, timeout: float,
            overrides: list[str] = (), provenance: dict | None = None, live: bool = False) -> Path:
    """One recorded run of ``law``; returns the bag directory."""
    run_dir = out / law
    run_dir.mkdir(parents=True, exist_ok=True)
    bag = run_dir / "bag"
    if bag.exists():
        for f in bag.iterdir():
            f.unlink()
        bag.rmdir()
    meta = run_dir / "run.yaml"
    meta.write_text(yaml.safe_dump({"control_law": law, "duration": duration, "params_file": str(params_file),
                                    "urdf": str(default_urdf()), "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
                                    "overrides": list(overrides),
                                    "provenance": {**(provenance or {}), "ros_domain_id": env["ROS_DOMAIN_ID"]}},
                                   sort_keys=False))
    common = ["--params-file", str(params_file)]
    for item in overrides:
        name, _, value = item.partition("=")
        common += ["-p", f"{name}:={value}"]
    logs = {name: run_dir / f"{name}.log" for name in ("recorder", "trajectory", "controller", "plant")}
    procs = {}
    try:
        ready = run_dir / "recorder.ready"
        ready.unlink(missing_ok=True)
        procs["recorder"] = start_node("recorder_node", ["-p", f"output:={bag}", "-p", f"metadata_file:={meta}",
                                                         "-p", "use_sim_time:=true",
                                                         "-p", f"ready_file:={ready}", "-p",
                                                         "ready_topics:=[/joint_commands, /reference]"],
                                       env, logs["recorder"])
        procs["trajectory"] = start_node("trajectory_node", [*common, "-p", "use_sim_time:=true"], env,
                                         logs["trajectory"])
        procs["controller"] = start_node("controller_node", [*common, "-p", "use_sim_time:=true", "-p",
                                                             f"control_law:={law}"], env, logs["controller"])
        _wait_for_file(ready, procs, logs, law, timeout=60.0)   # the recorder has seen controller and trajectory
        procs["plant"] = start_node("plant_node", [*common, "-p", f"duration:={duration}", "-p",
                                                   f"wait_for_subscribers:={3 if live else 2}", "-p",
                                                   f"summary_file:={run_dir / 'plant_summary.json'}"],
                                    env, logs["plant"])
        _wait_for_plant(law, procs, logs, duration, timeout, run_dir / "plant_summary.json")
    finally:
        order = [procs[k] for k in ("plant", "controller", "trajectory") if k in procs]
        stop(order)
        if "recorder" in procs:
            stop([procs["recorder"]], timeout=30)
    rc = procs["recorder"].returncode
    if rc != 0:
        raise ChildFailed(f"recorder_node exited with code {rc}; its log {logs['recorder']} ends:\n"
                          f"{_tail(logs['recorder'])}")
    return bag


def _wait_for_file(path: Path, procs: dict, logs: dict, law: str, timeout: float) -> None:
    """Until ``path`` exists; a node that dies meanwhile, or the timeout, stops the run."""
    deadline = time.monotonic() + timeout
    while not path.exists():
        for name, p in procs.items():
            if p.poll() is not None:
                raise ChildFailed(f"{name}_node of the {law} run died (exit code {p.returncode}) while starting; "
                                  f"its log {logs[name]} ends:\n{_tail(logs[name])}")
        if time.monotonic() > deadline:
            raise ChildFailed(f"the recorder of the {law} run did not see the controller and the trajectory in "
                              f"{timeout:g} s:\n{_tail(logs['recorder'])}")
        time.sleep(0.05)


def read_summary(path: Path) -> dict | None:
    """The plant's run summary (``summary_file``), None while there is none yet."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _wait_for_plant(law, procs, logs, duration, timeout, summary_file: Path) -> None:
    """Until the plant is done; a node that dies stops the run, naming it and its log."""
    start, shown = time.monotonic(), None
    while True:
        for name, p in procs.items():
            rc = p.poll()
            if rc is None or (name == "plant" and rc == 0):
                continue
            raise ChildFailed(f"{name}_node of the {law} run died (exit code {rc}); its log {logs[name]} ends:\n"
                              f"{_tail(logs[name])}")
        if procs["plant"].poll() == 0:
            print(f"\r  {law}: {duration:g}/{duration:g} s of sim time done{' ' * 20}", file=sys.stderr)
            return
        summary = read_summary(summary_file) or {}
        t = summary.get("time")
        if t is not None and int(t) != shown:
            shown = int(t)
            held = f", held: {summary['hold_reason']}" if summary.get("state") == "held" else ""
            print(f"\r  {law}: t = {t:5.1f}/{duration:g} s ({t / max(1e-9, time.monotonic() - start):.2f}x real "
                  f"time){held}", end="", file=sys.stderr, flush=True)
        if time.monotonic() - start > timeout:
            raise ChildFailed(f"the {law} run did not finish in {timeout:g} s:\n{_tail(logs['plant'])}")
        time.sleep(0.2)


def cmd_experiment(args) -> int:
    laws = args.laws or list(LAWS)
    bad = [n for n in laws if n not in LAWS]
    if bad:
        raise ValueError(f"unknown control law(s) {bad}; valid laws: {', '.join(LAWS)}")
    if args.duration is not None and not (args.duration > 0 and args.duration < 1e6):
        raise ValueError(f"--duration must be > 0 s of sim time, got {args.duration:g}")
    if Path(args.out).exists() and not Path(args.out).is_dir():
        raise ValueError(f"--out {args.out} is a file, not a directory")
    if not args.timeout > 0:
        raise ValueError(f"--timeout must be > 0 s, got {args.timeout:g}")
    if args.robot:   # every node on the robot, with its parameter file unless one is given
        robot_urdf(args.robot)
        args.set = [*(args.set or []), f"robot_description_file={args.robot}"]
        args.params_file = args.params_file or str(robot_params_file(args.robot))
    overrides = parse_overrides(args.set)   # refused here, before any node starts
    params_file = Path(args.params_file) if args.params_file else default_params_file()
    record = provenance.collect(sys.argv, overrides, params_file, program="ftc-ros",
                                urdf=robot_urdf(overrides.get("robot_description_file")))
    duration = args.duration if args.duration is not None else float(load_params_file(params_file)["duration"])
    out = Path(args.out)
    env = graph_env(args.domain_id)
    bags = []
    try:
        viewer = start_live_view(args, out, env) if args.live else None
    except ChildFailed as exc:
        print(f"ftc-ros experiment: {exc}", file=sys.stderr)
        return 1
    try:
        code = _run_laws(args, laws, out, duration, params_file, env, record, bags, viewer)
    finally:
        if viewer is not None:
            stop([viewer])
    if code:
        return code
    return _report(args, bags, out, duration, params_file, overrides, record)


def start_live_view(args, out: Path, env: dict):
    """foxglove_node for the whole experiment (each law's run in turn, on the same graph)."""
    out.mkdir(parents=True, exist_ok=True)
    viewer = start_node("foxglove_node", ["-p", f"port:={args.port}", "-p", "use_sim_time:=true"], env,
                        out / "foxglove.log")
    deadline = time.monotonic() + 30
    while "serving the graph" not in (out / "foxglove.log").read_text(errors="replace"):
        if viewer.poll() is not None or time.monotonic() > deadline:
            stop([viewer])
            raise ChildFailed(f"foxglove_node did not start; its log ends:\n{_tail(out / 'foxglove.log')}")
        time.sleep(0.1)
    print(f"live view: open Foxglove, connect to ws://localhost:{args.port} (layout: share/ftc_ros/foxglove/"
          "ftc_ros.json)", file=sys.stderr, flush=True)
    return viewer


def _run_laws(args, laws, out, duration, params_file, env, record, bags, viewer) -> int:
    for i, law in enumerate(laws):
        print(f"[{i + 1}/{len(laws)}] {law}: plant, trajectory, controller and recorder on ROS_DOMAIN_ID "
              f"{args.domain_id}", file=sys.stderr, flush=True)
        try:
            bags.append(run_law(law, out, duration, params_file, env, args.timeout, args.set or [],
                                {**record, "ros_domain_id": str(args.domain_id)}, live=viewer is not None))
        except ChildFailed as exc:
            print(f"\nftc-ros experiment: {exc}", file=sys.stderr)
            return 1
    return 0


def _report(args, bags, out, duration, params_file, overrides, record) -> int:
    runs = {}
    for bag in bags:
        run = read_run(bag)
        runs[run.law] = run
    summaries = [r.summary() for r in runs.values()]
    if args.ensemble:
        print(f"ensemble: {args.ensemble} in-process runs per law with q(0) perturbed by 1e-14 rad, for the spread "
              "of each MSE", file=sys.stderr, flush=True)
        sets = [{**load_params_file(params_file), "control_law": r.law, "duration": duration, **overrides}
                for r in runs.values()]
        add_ensembles(summaries, sets, args.ensemble, 2 * os.cpu_count())
    record["ros_domain_id"] = str(args.domain_id)
    report = write_report(runs, summaries, out, "ftc_ros: the paper's experiment over ROS 2", record)
    (out / "table2.json").write_text(jsonio.dumps({"runs": summaries}))
    print(f"\nTable 2 (MSE, rad^2), ours over ROS / paper ({summaries[0]['samples']} samples each):")
    print(table2_markdown(summaries))
    print(f"\nbags, figures and {report} are under {out}/", file=sys.stderr)
    return 0


def register(sub) -> None:
    p = sub.add_parser("experiment", help="the paper's experiment over ROS: one recorded run per law, then report",
                       description="For each law: start recorder, trajectory, controller and plant as separate "
                                   "processes (lockstep, on their own ROS_DOMAIN_ID), record one MCAP bag, stop "
                                   "them cleanly; then Table 2, Figures 3-5 and report.md from the bags, with "
                                   "each law's MSE spread from an in-process ensemble and the run's provenance.")
    p.add_argument("--laws", nargs="+", help=f"default: all ({', '.join(LAWS)})")
    p.add_argument("--out", default="runs", help="output directory (default runs/)")
    p.add_argument("--duration", type=float, help="seconds of sim time (default: the params file's, 20)")
    p.add_argument("--params-file", help="ROS 2 parameter file for all nodes (default config/paper.yaml)")
    p.add_argument("--domain-id", type=int, default=DOMAIN_DEFAULT, help="ROS_DOMAIN_ID of the run's graph")
    p.add_argument("--timeout", type=float, default=900.0, help="wall seconds a run may take")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="a parameter for every node (-p NAME:=VALUE), e.g. --set fault.onset=2.0")
    add_robot_option(p)
    p.add_argument("--live", action="store_true", help="also serve the running graph to Foxglove (foxglove_node) "
                                                        "at ws://localhost:PORT while the laws run")
    p.add_argument("--port", type=int, default=8765, help="--live: the WebSocket port (default 8765)")
    p.add_argument("--ensemble", type=int, default=8, metavar="N",
                   help="N in-process runs per law with q(0) perturbed by 1e-14 rad, to show the spread of an MSE "
                        "that is not defined to the printed precision (default 8; 0: none)")
    p.set_defaults(func=cmd_experiment)

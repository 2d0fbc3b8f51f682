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

from ..arm.model import RobotModel
from ..arm.resources import default_params_file, default_urdf, robot_params_file, robot_urdf
from ..bag.reader import BagError, read_run
from ..laws import LAWS, PAPER_LAWS
from ..params.files import load_params_file
from ..params.schema import check_params_file
from ..results import provenance
from ..results.layout import write_layout
from ..results.report import write_report
from ..results.tables import table2_markdown
from ..run.scenario import Scenario
from ..run.simulator import divergence
from ..studies.study import event_texts
from ..wire import jsonio
from .argtypes import integer, real, writable_dir
from .core_commands import (
    add_engine_option,
    add_ensembles,
    add_event_option,
    add_robot_option,
    resolve_laws,
    wrong_runs_exit,
)
from .graph import ChildFailed, DomainBusy, DomainLease, GraphRunner, read_json, requested_domain, tail
from .overrides import parse_overrides

#: Seconds the first run of an experiment looks at its domain for another graph (beside its start):
#: a participant already there is seen only at its next announcement, about 3 s apart here.
PROBE_S = 3.5


def run_law(law: str, out: Path, duration: float, params_file: Path, lease: DomainLease, timeout: float,
            overrides: list[str] = (), provenance: dict | None = None, live: bool = False,
            probe: float = 0.0, pin: bool = False) -> Path:
    """One recorded run of ``law`` on the leased domain (:class:`GraphRunner`); returns the bag directory.
    Another graph on the domain before the run (``probe`` s of looking) or a foreign publisher on the
    run's topics during it is an error of the run (:class:`ChildFailed`)."""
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
                                    "provenance": {**(provenance or {}), "ros_domain_id": str(lease.domain)}},
                                   sort_keys=False))
    common = ["--params-file", str(params_file)]
    for item in overrides:
        name, _, value = item.partition("=")
        common += ["-p", f"{name}:={value}"]
    summary_file = run_dir / "plant_summary.json"
    summary_file.unlink(missing_ok=True)
    graph = GraphRunner(run_dir, lease, label=f"{law} run")
    try:
        graph.start_run(law, common, plant=["-p", f"duration:={duration}", "-p", f"summary_file:={summary_file}"],
                        recorder=["-p", f"output:={bag}", "-p", f"metadata_file:={meta}"], observers=int(live),
                        probe=probe, pin=pin)
        if graph.pinned is not None:
            print(f"  pinned: plant, controller and trajectory on CPU {graph.pinned[0]}, the recorder on CPU "
                  f"{graph.pinned[1]}", file=sys.stderr, flush=True)
        summary = graph.wait_plant(summary_file, duration, timeout, show=True)
    finally:
        graph.stop()
    rc = graph.procs["recorder"].returncode
    if rc != 0:
        raise ChildFailed(f"recorder_node exited with code {rc}; its log {graph.logs['recorder']} ends:\n"
                          f"{graph.tail('recorder')}")
    foreign = foreign_in_summary(summary)
    if foreign:
        raise ChildFailed(f"the {law} run was not alone on ROS_DOMAIN_ID {lease.domain}: {foreign}; its bag "
                          f"{bag} mixes graphs and is not reported")
    return bag


def foreign_in_summary(summary: dict) -> str:
    """What the plant's summary says of other publishers of /joint_commands ("" when none)."""
    commands = summary.get("command_publishers_seen") or summary.get("command_publishers") or []
    states = summary.get("state_publishers_seen") or []
    parts = []
    if summary.get("foreign") or len(commands) > 1:
        parts.append(f"{summary.get('foreign', 0)} foreign commands, publishers of /joint_commands seen at once: "
                     f"{', '.join(commands) or 'unknown'}")
    if len(states) > 1:
        parts.append(f"publishers of /joint_states seen at once: {', '.join(states)}")
    return "; ".join(parts)


def cmd_experiment(args) -> int:
    """``ftc-ros experiment``: each law over a real ROS graph in lockstep (an isolated domain), a bag each, Table
    2 and Figures 3-5."""
    laws = resolve_laws(args.laws)
    if args.duration is not None and not (args.duration > 0 and args.duration < 1e6):
        raise ValueError(f"--duration must be > 0 s of sim time, got {args.duration:g}")
    writable_dir(args.out, "--out")
    if not args.timeout > 0:
        raise ValueError(f"--timeout must be > 0 s, got {args.timeout:g}")
    if args.engine:   # the plant's forward dynamics
        args.set = [*(args.set or []), f"engine={args.engine}"]
    if args.robot:   # every node on the robot, with its parameter file unless one is given
        robot_urdf(args.robot)
        args.set = [*(args.set or []), f"robot_description_file={args.robot}"]
        args.params_file = args.params_file or str(robot_params_file(args.robot))
    overrides = parse_overrides(args.set)   # refused here, before any node starts
    if args.event:   # checked here too, and against the nodes' rules as the runs will apply them
        args.set = [*(args.set or []), "events=" + json.dumps(event_texts(args.event))]
        overrides = parse_overrides(args.set)
    params_file = Path(args.params_file) if args.params_file else default_params_file()
    check_params_file(params_file)   # an unknown or mistyped name is refused, as --set refuses it
    for law in laws:   # every value and event against the nodes' rules, before any node starts
        Scenario.from_params({**load_params_file(params_file), **overrides, "control_law": law})
    record = provenance.collect(sys.argv, overrides, params_file, program="ftc-ros",
                                urdf=robot_urdf(overrides.get("robot_description_file")))
    duration = args.duration if args.duration is not None else float(load_params_file(params_file)["duration"])
    out = Path(args.out)
    try:   # a graph no one else is on: the user's ROS_DOMAIN_ID, or a free one reserved for this run
        lease = DomainLease.reserve(requested_domain(args.domain_id))
    except DomainBusy as exc:
        raise ValueError(str(exc)) from None
    bags = []
    try:
        viewer = start_live_view(args, out, lease) if args.live else None
        try:
            _run_laws(laws, out, duration, params_file, lease, args, record, bags, viewer is not None)
        finally:
            if viewer is not None:
                viewer.close()
    except ChildFailed as exc:
        print(f"\nftc-ros experiment: {exc}", file=sys.stderr)
        return 1
    finally:
        lease.release()
    record["ros_domain_id"] = str(lease.domain)
    return _report(args, bags, out, duration, params_file, overrides, record)


def start_live_view(args, out: Path, lease: DomainLease) -> GraphRunner:
    """foxglove_node for the whole experiment (each law's run in turn, on the same graph)."""
    viewer = GraphRunner(out, lease, label="live view")
    writable = ["-p", f"writable:={list(args.writable)}"] if args.writable else []
    viewer.start("foxglove", "foxglove_node", ["-p", f"port:={args.port}", "-p", "use_sim_time:=true", *writable])
    try:
        viewer.wait_until(lambda: "serving the graph" in tail(viewer.logs["foxglove"], 50), 30,
                          "foxglove_node to serve the graph", period=0.1)
    except ChildFailed:
        viewer.close()
        raise
    layout = write_layout(RobotModel(robot_urdf(args.robot)).n, out / "foxglove_layout.json")   # this robot's joints
    print(f"live view: open Foxglove, connect to ws://localhost:{args.port} (import the layout {layout})",
          file=sys.stderr, flush=True)
    return viewer


def _run_laws(laws, out, duration, params_file, lease, args, record, bags, live: bool) -> None:
    for i, law in enumerate(laws):
        how = "the domain you set" if lease.requested else "reserved for this run"
        print(f"[{i + 1}/{len(laws)}] {law}: plant, trajectory, controller and recorder on ROS_DOMAIN_ID "
              f"{lease.domain} ({how})", file=sys.stderr, flush=True)
        bags.append(run_law(law, out, duration, params_file, lease, args.timeout, args.set or [],
                            {**record, "ros_domain_id": str(lease.domain)}, live=live,
                            probe=PROBE_S if i == 0 else 0.0, pin=getattr(args, "pin", False)))


def _report(args, bags, out, duration, params_file, overrides, record) -> int:
    runs, plants = {}, {}
    for bag in bags:
        run = read_run(bag)
        try:
            run.lost = run.check_complete()
        except BagError as exc:   # a lockstep bag with a hole: the run failed, its numbers are not shown
            print(f"ftc-ros experiment: {exc}", file=sys.stderr)
            return 1
        runs[run.law] = run
        plants[run.law] = read_json(Path(bag).parent / "plant_summary.json") or {}
    summaries = [{**r.summary(), "lost": r.lost} for r in runs.values()]
    for s in summaries:   # the run's verdict, from its plant's counts (as simulate's)
        mse = [v for v in s["mse"].values()]
        why = divergence(plants[s["control_law"]], sum(mse) if None not in mse else float("nan"))
        s.update(diverged=why is not None, diverged_reason=why)
    if args.ensemble:
        print(f"ensemble: {args.ensemble} in-process runs per law with q(0) perturbed by 1e-14 rad, for the spread "
              "of each MSE", file=sys.stderr, flush=True)
        sets = [{**load_params_file(params_file), "control_law": r.law, "duration": duration, **overrides}
                for r in runs.values()]
        add_ensembles(summaries, sets, args.ensemble, 2 * os.cpu_count())
    report = write_report(runs, summaries, out, "ftc_ros: the paper's experiment over ROS 2", record)
    (out / "table2.json").write_text(jsonio.dumps({"runs": summaries}))
    engines = ", ".join(dict.fromkeys(r.engine for r in runs.values()))
    print(f"\nTable 2 (MSE, rad^2), ours over ROS / paper ({summaries[0]['samples']} samples each, engine "
          f"{engines}):")
    print(table2_markdown(summaries))
    print(f"\nbags, figures and {report} are under {out}/", file=sys.stderr)
    return wrong_runs_exit("experiment", summaries)


def register(sub) -> None:
    p = sub.add_parser("experiment", help="the paper's experiment over ROS: one recorded run per law, then report",
                       description="For each law: start recorder, trajectory, controller and plant as separate "
                                   "processes (lockstep, on their own ROS_DOMAIN_ID), record one MCAP bag, stop "
                                   "them cleanly; then Table 2, Figures 3-5 and report.md from the bags, with "
                                   "each law's MSE spread from an in-process ensemble and the run's provenance.")
    p.add_argument("--laws", nargs="+", help=f"default: the paper's four ({', '.join(PAPER_LAWS)}); all: every "
                                             f"registered law ({', '.join(LAWS)})")
    p.add_argument("--out", default="runs", help="output directory (default runs/)")
    p.add_argument("--duration", type=real(), help="seconds of sim time (default: the params file's, 20)")
    p.add_argument("--params-file", help="ROS 2 parameter file for all nodes (default config/paper.yaml)")
    p.add_argument("--domain-id", type=integer(0, 232), default=None,
                   help="ROS_DOMAIN_ID of the run's graph (default: ROS_DOMAIN_ID when set, else a free domain "
                        "in 1-100 reserved for this run, as domain_coordinator reserves ROS tests' domains)")
    p.add_argument("--timeout", type=real(hi=1e7), default=900.0, help="wall seconds a run may take")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="a parameter for every node (-p NAME:=VALUE), e.g. --set fault.onset=2.0")
    add_robot_option(p)
    add_engine_option(p)
    add_event_option(p)
    p.add_argument("--live", action="store_true", help="also serve the running graph to Foxglove (foxglove_node) "
                                                        "at ws://localhost:PORT while the laws run")
    p.add_argument("--port", type=integer(1, 65535), default=8765, help="--live: the WebSocket port (default 8765)")
    p.add_argument("--writable", action="append", metavar="PATTERN", default=[],
                   help="--live: a /<node>.<name> pattern Foxglove may set (repeatable; default none: read-only), "
                        "e.g. --writable /controller.control_law")
    p.add_argument("--pin", action="store_true",
                   help="pin the lockstep ping-pong (plant, controller, trajectory) to the least busy CPU and the "
                        "recorder to the next (cpu_affinity; docs/performance-notes.md has what it bought here)")
    p.add_argument("--ensemble", type=integer(0, 10000), default=8, metavar="N",
                   help="N in-process runs per law with q(0) perturbed by 1e-14 rad, to show the spread of an MSE "
                        "that is not defined to the printed precision (default 8; 0: none)")
    p.set_defaults(func=cmd_experiment)

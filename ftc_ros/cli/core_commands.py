"""In-process subcommands: ``simulate``, ``sweep`` and ``bench`` (no ROS graph)."""

from __future__ import annotations

import json
import multiprocessing
import sys
from pathlib import Path

import yaml

from ..arm.engines import ENGINES
from ..arm.model import RobotModel
from ..arm.resources import robot_params_file, robot_urdf
from ..laws import LAWS, PAPER_LAWS
from ..params.files import load_params_file
from ..params.schema import check_known, check_params_file
from ..results import provenance
from ..results.ensemble import perturbed_params, spread
from ..results.layout import layout_for, write_layout
from ..results.tables import metrics_markdown, number, table2_markdown
from ..run.batch import BATCH_SIZE, groups, simulate_many
from ..run.bench import run_core_bench
from ..run.executor import execute
from ..run.scenario import Scenario
from ..run.simulator import SimResult
from ..studies.runner import dask_client, plot_study, run_study, summary_markdown, wall_summary
from ..studies.study import event_texts, load_study, parse_study, study_size
from ..wire import jsonio
from .argtypes import integer, real, writable_dir
from .bench_ros import memory_rows, run_ros_bench
from .overrides import apply_overrides, parse_overrides


def add_scenario_options(p, ensemble: bool = True) -> None:
    """The options of one scenario (``simulate``, ``sweep``, ``tune``); ``--ensemble`` only where it is used."""
    p.add_argument("--duration", type=real(), help="seconds of sim time (default: the params file's, 20)")
    p.add_argument("--control-period", type=real(hi=10.0), help="control period in s (default 0.001)")
    p.add_argument("--params-file", help="ROS 2 parameter file (default: the packaged config/paper.yaml, or the "
                                         "robot's config/<robot>.yaml with --robot)")
    add_robot_option(p)
    add_engine_option(p)
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="override one parameter, e.g. --set nn_stsmc.eta=0.02 --set fault.enabled=false")
    add_event_option(p)
    if ensemble:
        p.add_argument("--ensemble", type=integer(0, 10000), default=0, metavar="N",
                       help="also run N copies with q(0) perturbed by 1e-14 rad (seeded) and show the MSE's mean "
                            "and spread where it exceeds the printed precision (default 0: none)")
    p.add_argument("--jobs", type=integer(1, 1024), default=2 * multiprocessing.cpu_count(),
                   help="runs simulated in parallel processes (default: twice the cores, so that time-slicing "
                        "evens out runs of unequal length)")


def add_event_option(p) -> None:
    p.add_argument("--event", action="append", metavar="T:NODE:NAME=VALUE",
                   help="set NODE's parameter NAME to VALUE at the first control period whose time is >= T s "
                        "(repeatable), e.g. --event 12.0:/controller:control_law=aftc_stsmc")


def add_engine_option(p) -> None:
    p.add_argument("--engine", choices=ENGINES, help="the plant's forward dynamics: pinocchio (default, the "
                                                    "reference), serial (the package's own compiled ABA for revolute "
                                                    "arms: about 2x cheaper, equal within round-off) or mujoco (the "
                                                    "same RK4, faults, uncertainty and saturation around MuJoCo's "
                                                    "mj_forward)")


def add_robot_option(p) -> None:
    p.add_argument("--robot", metavar="NAME|PATH",
                   help="another robot: a name from example-robot-data (ur3, ur5, ur10, panda, z1) or a URDF path; "
                        "its parameter file is config/<NAME>.yaml, or give --params-file")


def robot_base(args) -> dict:
    """The run's parameter file (the robot's own with --robot) with the robot set."""
    robot = getattr(args, "robot", None)
    path = args.params_file or (robot_params_file(robot) if robot else None)
    check_params_file(path)   # an unknown or mistyped name is refused, as --set refuses it
    flat = load_params_file(path)
    if robot:
        robot_urdf(robot)   # an unknown name or a missing file: said now
        flat["robot_description_file"] = str(robot)
    return flat


def scenario_params(args, law: str) -> dict:
    """The flat parameters of one run: the robot's file, ``--duration``, ``--control-period``, ``--engine``,
    ``--set`` and ``--event``, checked."""
    flat = command_line_settings({**robot_base(args), "control_law": law}, args)
    if getattr(args, "event", None):
        flat["events"] = event_texts(args.event)
    return flat


def command_line_settings(flat: dict, args) -> dict:
    """``--duration``, ``--control-period``, ``--engine`` and then ``--set`` over ``flat`` (a parameter
    file's values, or a study's on top of them), checked."""
    flat = dict(flat)
    for option in ("duration", "control_period"):
        value = getattr(args, option, None)
        if value is not None and not (value > 0 and value < 1e6):
            raise ValueError(f"--{option.replace('_', '-')} must be a positive number of seconds, got {value:g}")
        if value is not None:
            flat[option] = value
    if getattr(args, "engine", None):
        flat["engine"] = args.engine
    return apply_overrides(flat, args.set)


def _run_batch(param_sets: list[dict]) -> list[SimResult]:
    """Simulate parameter sets, in batches where they can share one (each row equals its single run)."""
    results = simulate_many([Scenario.from_params(flat) for flat in param_sets])
    for result in results:
        if isinstance(result, Exception):
            raise result
    return results


def run_many(param_sets: list[dict], jobs: int, label=lambda f: f["control_law"], client=None) -> list[SimResult]:
    """Simulate each parameter set (:func:`ftc_ros.run.executor.execute`: here, ``jobs`` processes or a
    Dask ``client``; a task is a batch of runs of one law), reporting progress on stderr; results in
    the order given."""
    for flat in param_sets:  # fail fast, in this process, on a bad configuration
        Scenario.from_params(flat)
    workers = jobs or multiprocessing.cpu_count()
    size = max(1, min(BATCH_SIZE, -(-len(param_sets) // max(1, workers))))
    tasks = groups([flat.get("control_law") for flat in param_sets], size)
    out: list[SimResult] = [None] * len(param_sets)   # type: ignore[list-item]
    count = 0
    for t, results in execute(_run_batch, [([param_sets[i] for i in task],) for task in tasks], jobs, client):
        for i, result in zip(tasks[t], results):
            out[i] = result
            count += 1
            print(f"[{count}/{len(param_sets)}] {label(param_sets[i])} done", file=sys.stderr, flush=True)
    return out


def resolve_laws(names: list[str]) -> list[str]:
    """The laws to run: the names given (each checked); none: the paper's four; ``all``: every
    registered law (the baselines and any plugin too)."""
    if not names:
        return list(PAPER_LAWS)
    if names == ["all"]:
        return list(LAWS)
    bad = [n for n in names if n not in LAWS]
    if bad:
        raise ValueError(f"unknown control law(s) {bad}; valid laws: {', '.join(LAWS)} (or 'all')")
    return names


def add_ensembles(summaries: list[dict], param_sets: list[dict], runs: int, jobs: int) -> None:
    """Attach ``ensemble`` (:func:`ftc_ros.results.ensemble.spread`) to each summary, from ``runs`` perturbed copies."""
    if runs < 2:
        if runs == 1:
            raise ValueError("--ensemble needs at least 2 runs to measure a spread")
        return
    sets = []
    for flat in param_sets:
        sets += perturbed_params(flat, runs, Scenario.from_params(flat).model.n)
    results = run_many(sets, jobs, label=lambda f: f"{f['control_law']} ensemble")
    for i, summary in enumerate(summaries):
        members = [r.metrics()["mse"] for r in results[i * runs:(i + 1) * runs]]
        summary["ensemble"] = spread(members)


#: The exit code of a command whose run diverged (braked, refused its own output, ended early, not finite);
#: 2 stays bad input, 1 an error.
WRONG_RUN = 3


def wrong_runs_exit(command: str, summaries: list[dict]) -> int:
    """:data:`WRONG_RUN`, said in one line naming each run and why, when a run diverged; else 0."""
    wrong = [f"{s['control_law']}: {s.get('diverged_reason') or 'diverged'}" for s in summaries if s.get("diverged")]
    if not wrong:
        return 0
    print(f"ftc-ros {command}: {len(wrong)} of {len(summaries)} runs diverged ({'; '.join(wrong)})", file=sys.stderr)
    return WRONG_RUN


def cmd_simulate(args) -> int:
    """``ftc-ros simulate``: the scenario in one process, no ROS graph; Table 2, JSON, figures, ensembles."""
    if args.plots:
        writable_dir(args.plots, "--plots")
    laws = resolve_laws(args.law)
    param_sets = [scenario_params(args, law) for law in laws]
    results = run_many(param_sets, args.jobs)
    summaries = [r.summary("simulate") for r in results]
    add_ensembles(summaries, param_sets, args.ensemble, args.jobs)
    if args.plots:
        from ..results.figures import write_figures  # matplotlib: only when figures are drawn
        write_figures({r.law: r for r in results}, Path(args.plots))
    if args.json:
        print(jsonio.dumps({"runs": summaries, "provenance": provenance.collect(
            sys.argv, parse_overrides(args.set), args.params_file, program="ftc-ros",
            urdf=robot_urdf(param_sets[0].get("robot_description_file")))}))
        return wrong_runs_exit("simulate", summaries)
    engines = ", ".join(dict.fromkeys(str(r.params["engine"]) for r in results))
    print(f"Table 2 (MSE, rad^2): ours from `ftc-ros simulate`, {summaries[0]['samples']} samples, "
          f"{summaries[0]['duration_s']:g} s, engine {engines}")
    print(table2_markdown(summaries))
    if any("peak_abs_error_after_onset" in s for s in summaries):
        print()
        print(metrics_markdown(summaries))
    walls = ", ".join(f"{s['control_law']} {s['wall_time_s']:.1f} s" for s in summaries)
    print(f"\nwall time: {walls}", file=sys.stderr)
    return wrong_runs_exit("simulate", summaries)


def parse_values(text: str) -> list:
    """``--values``: a YAML flow list without its brackets, e.g. ``0.1,0.2`` or ``[80,80,110],[100,100,130]``."""
    try:
        values = yaml.safe_load(f"[{text}]")
    except yaml.YAMLError as exc:
        raise ValueError(f"--values {text!r} is not a comma-separated list of values (YAML flow style): "
                         f"{str(exc).splitlines()[0]}") from None
    if not values:
        raise ValueError("--values needs at least one value")
    return values


def study_from_flags(args) -> dict:
    """A study document from ``--grid NAME=V1,V2``, ``--random NAME=DIST:A,B``, ``--runs``, ``--seed``."""
    doc: dict = {"laws": args.laws or ["all"], "runs": args.runs, "seed": args.seed, "grid": {}, "random": {}}
    for item in args.grid or []:
        name, sep, values = item.partition("=")
        if not sep:
            raise ValueError(f"--grid expects NAME=V1,V2,..., got {item!r}")
        doc["grid"][name] = parse_values(values)
    for item in args.random or []:
        name, sep, spec = item.partition("=")
        kind, sep2, values = spec.partition(":")
        if not (sep and sep2):
            raise ValueError(f"--random expects NAME=DIST:A,B (e.g. fault.onset=uniform:2,8), got {item!r}")
        doc["random"][name] = {kind: parse_values(values)}
    return doc


STUDY_SIZE_GUARD = 100_000   # runs; a bigger study asks for --yes (a typo in runs: or a grid costs days)


def cmd_study(args) -> int:
    """``sweep --study FILE`` or ``--grid``/``--random``: the tidy table, summary and plots in --out."""
    import time

    study = load_study(args.study) if args.study else parse_study(study_from_flags(args))
    if args.study and args.laws:   # a study file's laws, narrowed from the command line
        bad = [law for law in args.laws if law not in LAWS]
        if bad:
            raise ValueError(f"unknown control law(s) {bad}; valid laws: {', '.join(LAWS)}")
        study.laws = list(args.laws)
    size = study_size(study)
    if size > STUDY_SIZE_GUARD and not args.yes:
        points = size // len(study.laws) // study.runs
        raise ValueError(f"the study has {size:,} runs ({len(study.laws)} laws x {points:,} grid points x "
                         f"{study.runs:,} draws); --yes runs it anyway")
    if study.params_file and not args.params_file:
        args.params_file = study.params_file
    flat = command_line_settings({**robot_base(args), **study.settings}, args)
    if args.event:   # after the study's own events
        flat["events"] = [*(flat.get("events") or []), *event_texts(args.event)]
    Scenario.from_params({**flat, "control_law": study.laws[0]})   # a bad base configuration: refused now
    writable_dir(args.out, "--out")   # before any run: a read-only --out, or a file, would lose them all
    out = Path(args.out)
    table = out / args.table
    started = time.monotonic()
    rows = run_study(study, flat, table, args.jobs, args.scheduler)
    plots = plot_study(rows, study, out)
    if args.json:
        print(jsonio.dumps({"table": str(table), "runs": rows}))
        return 0
    print(summary_markdown(rows))
    print(f"\n{wall_summary(rows, started)}; table {table}; plots: {', '.join(str(p) for p in plots)}",
          file=sys.stderr)
    return 0


def cmd_sweep(args) -> int:
    """``ftc-ros sweep``: a one-parameter sweep or a study (grids, seeded draws), locally or on Dask, resumable."""
    if args.study or args.grid or args.random:
        return cmd_study(args)
    if not (args.law and args.param and args.values):
        raise ValueError("sweep needs --law, --param and --values (one parameter), or --study FILE, or "
                         "--grid/--random (a study)")
    name = args.param
    values = parse_values(args.values)
    for value in values:   # the name, and every value of its type, before anything runs
        check_known([name], {name: value})
    base = scenario_params(args, args.law)
    sets = [dict(base, **{name: v}) for v in values]
    client = None
    if args.scheduler:
        client = dask_client(args.scheduler)
    try:
        results = run_many(sets, args.jobs, label=lambda f: f"{args.law} {name}={f[name]}", client=client)
    finally:
        if client is not None:
            client.close()
    rows = [{"value": v, **r.summary("simulate")} for v, r in zip(values, results)]
    if args.json:
        print(jsonio.dumps({"law": args.law, "param": name, "runs": rows}))
        return 0
    joints = list(rows[0]["mse"])
    print(f"| {name} | " + " | ".join(f"MSE {j}" for j in joints) + " | " +
          " | ".join(f"peak {j}" for j in joints) + " |")
    print("| --- |" + " --- |" * (2 * len(joints)))
    for row in rows:
        peaks = row.get("peak_abs_error_after_onset", {})
        print(f"| {row['value']} | " + " | ".join(number(row["mse"][j]) for j in joints) + " | " +
              " | ".join(number(peaks.get(j), ".2e") for j in joints) + " |")
    return 0


def cmd_bench(args) -> int:
    """``ftc-ros bench core|ros|all|memory``: the benchmarks, ratios measured side by side in one run
    (docs/performance.md, from all of them: ``python scripts/perfdoc.py``, developer tooling)."""
    import platform
    print(f"`ftc-ros bench {' '.join(sys.argv[2:])}` on {platform.machine()}, {multiprocessing.cpu_count()} cores, "
          f"Python {platform.python_version()}\n")
    if args.what in ("core", "all"):
        print(run_core_bench(duration=args.duration or 20.0, repeat=args.repeat))
        print()
    if args.what in ("ros", "all"):
        print(run_ros_bench(realtime_s=args.realtime, plot=Path(args.plot) if args.plot else None))
    if args.what == "memory":
        if not args.minutes > 0:
            raise ValueError("bench memory needs --minutes > 0")
        print("\n".join(memory_rows(args.minutes * 60.0)))
    return 0


def cmd_layout(args) -> int:
    """``ftc-ros layout``: the Foxglove layout for a robot's joints (:mod:`ftc_ros.results.layout`)."""
    n = RobotModel(robot_urdf(args.robot)).n
    if args.out:
        print(f"wrote {write_layout(n, Path(args.out))} ({n} joints)", file=sys.stderr)
    else:
        print(json.dumps(layout_for(n), indent=2))
    return 0


def register(sub) -> None:
    p = sub.add_parser("layout", help="the Foxglove layout for a robot (its joints in every plot)",
                       description="Write the live view's Foxglove layout (foxglove/ftc_ros.json) with one plot "
                                   "line per joint of the robot, for Foxglove's Import layout.")
    add_robot_option(p)
    p.add_argument("--out", help="file to write (default: standard output)")
    p.set_defaults(func=cmd_layout)
    p = sub.add_parser("simulate", help="the paper's scenario in one process (no ROS graph)",
                       description="Run the scenario of the parameter file (default: the paper's) in one process, "
                                   "with the same plant, laws and run rules as the ROS nodes (lockstep over ROS "
                                   "gives the same numbers bit for bit), and print Table 2.")
    p.add_argument("--law", nargs="+", default=[], help=f"{' | '.join(LAWS)} | all (default: the paper's four, "
                                                        f"{', '.join(PAPER_LAWS)}; all: every registered law)")
    p.add_argument("--json", action="store_true", help="one JSON object, as in the interface contract, with the "
                                                         "run's provenance")
    p.add_argument("--plots", metavar="DIR", help="also write Figures 3-5 (PNG 300 dpi, PDF, SVG) into DIR")
    add_scenario_options(p)
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("sweep", help="one parameter's values, or a study: grids and Monte Carlo draws",
                       description="Simulate one law for each value of one parameter (--law --param --values), or "
                                   "run a study (--study FILE, or --grid/--random): grids over any parameter and "
                                   "seeded random draws over faults, uncertainty and the initial error, one tidy "
                                   "table row per run (resumed when rerun), summaries per law and plots. Local "
                                   "processes by default; a Dask cluster with --scheduler.")
    p.add_argument("--law", choices=list(LAWS), help="one-parameter sweep: the law to run")
    p.add_argument("--param", help="one-parameter sweep: parameter name, e.g. nn_stsmc.eta")
    p.add_argument("--values", help="one-parameter sweep: comma-separated values, e.g. 0.001,0.01,0.1")
    p.add_argument("--study", metavar="FILE",
                   help="a study file (YAML; see ftc_ros/studies/study.py and docs/studies.md)")
    p.add_argument("--grid", action="append", metavar="NAME=V1,V2", help="study: a grid axis (repeat for 2-D)")
    p.add_argument("--random", action="append", metavar="NAME=DIST:A,B",
                   help="study: a random draw, e.g. fault.onset=uniform:2,8 (uniform, loguniform, normal, "
                        "integer, choice)")
    p.add_argument("--laws", nargs="+", help="study: the laws (default: the paper's four; all: every registered law)")
    p.add_argument("--yes", action="store_true", help=f"run a study of more than {STUDY_SIZE_GUARD:,} runs")
    p.add_argument("--runs", type=integer(1), default=1, help="study: draws per law and grid point (default 1)")
    p.add_argument("--seed", type=integer(0), default=0, help="study: the seed of the draws (default 0)")
    p.add_argument("--out", default="studies", help="study: directory of the table and plots (default studies/)")
    p.add_argument("--table", default="runs.csv", help="study: table file name in --out; .parquet for Parquet "
                                                        "(default runs.csv)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this Dask distributed scheduler")
    p.add_argument("--json", action="store_true", help='one JSON object: {"law", "param", "runs": [{"value", '
                                                         '"mse", ...}]}')
    add_scenario_options(p, ensemble=False)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("bench", help="benchmarks: the core (us per step) and the ROS loop (steps/s, latency)",
                       description="Benchmarks, printed as markdown tables with every ratio measured side by side "
                                   "in one run (docs/performance.md has the latest output).")
    p.add_argument("what", nargs="?", choices=["core", "ros", "all", "memory"], default="core",
                   help="core: plant period, control steps, scenario steps/s, batches; ros: the DDS graph "
                        "(lockstep, realtime, recorder, replay); all: both; memory: every node's RSS over a long "
                        "realtime run with the recorder (--minutes) (default core). docs/performance.md: "
                        "python scripts/perfdoc.py")
    p.add_argument("--minutes", type=real(strict=False), default=10.0,
                   help="memory: minutes of the memory benchmark's realtime run (default 10)")
    p.add_argument("--realtime", type=real(strict=False), default=60.0, help="seconds of the realtime run (0: skip)")
    p.add_argument("--duration", type=real(), help="scenario length for the steps/s figure (default 20)")
    p.add_argument("--repeat", type=integer(1), default=2000, help="steps timed per micro-benchmark")
    p.add_argument("--plot", metavar="PNG", help="ros: also draw the realtime figures into PNG")
    p.set_defaults(func=cmd_bench)

"""``ftc-ros benchmark``: the FTC suite, every law on the same seeded draws, a leaderboard."""

from __future__ import annotations

import multiprocessing
import shlex
import sys
from pathlib import Path

from ..studies.benchmark import default_suite, load_suite, run_benchmark, write_outputs
from ..studies.runner import dask_client
from ..wire import jsonio
from .argtypes import integer, real, writable_dir
from .core_commands import add_engine_option, resolve_laws


def cmd_benchmark(args) -> int:
    """``ftc-ros benchmark``: load and check the suite, run it (local pool or Dask), write the
    leaderboard and the JSON; ``--json`` prints the JSON too."""
    suite_dir = Path(args.suite) if args.suite else default_suite()
    laws = resolve_laws(args.laws or ["all"])
    suite = load_suite(suite_dir, args.draws, args.duration, args.engine)   # every file checked before any run
    writable_dir(args.out, "--out")   # before any run
    client = dask_client(args.scheduler) if args.scheduler else None
    total = len(suite) * len(laws) * args.draws
    print(f"benchmark {suite_dir.name}: {len(suite)} scenarios x {len(laws)} laws x {args.draws} draws = {total} "
          "runs", file=sys.stderr, flush=True)
    out = Path(args.out)
    result = run_benchmark(suite, laws, args.jobs, client, table=out / "runs.csv", suite_name=suite_dir.name)
    command = "ftc-ros " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[1:] else "ftc-ros benchmark"
    write_outputs(result, out, command)
    print(f"leaderboard: {out / 'leaderboard.md'} (runs: {out / 'runs.csv'}, plots: ranks.png, mse.png)",
          file=sys.stderr)
    if args.json:
        print(jsonio.dumps({k: v for k, v in result.items() if k != "runs"}))
    return 0


def register(sub) -> None:
    """``ftc-ros benchmark`` and its options."""
    p = sub.add_parser("benchmark", help="the FTC benchmark: a suite of scenarios, every law, a leaderboard",
                       description="Run every law on every scenario of a suite, on the same seeded draws; per cell "
                                   "the mean MSE with a 95 %% bootstrap interval, peak error, settling time, RMS "
                                   "torque, chatter and divergence; a ranking per scenario and overall. Writes "
                                   "leaderboard.md, benchmark.json, runs.csv (every run; a rerun resumes from it) "
                                   "and plots in --out.")
    p.add_argument("--suite", metavar="DIR", help="a directory of scenario files (default: the packaged suite-v2)")
    p.add_argument("--laws", nargs="+", help="laws to rank (default all registered: the paper's four, the "
                                             "baselines and the variants)")
    p.add_argument("--draws", type=integer(1, 100000), default=10, metavar="N", help="draws per scenario and law "
                                                                                    "(default 10)")
    p.add_argument("--duration", type=real(hi=1e5), help="seconds of sim time per run (default: each scenario's)")
    add_engine_option(p)
    p.add_argument("--out", default="benchmark-results", help="output directory (default benchmark-results)")
    p.add_argument("--json", action="store_true", help="print the cells and the ranking as JSON")
    p.add_argument("--jobs", type=integer(1, 1024), default=2 * multiprocessing.cpu_count(),
                   help="runs in parallel processes (default: twice the cores)")
    p.add_argument("--scheduler", metavar="URL", help="run on a Dask cluster (tcp://HOST:PORT)")
    p.set_defaults(func=cmd_benchmark)

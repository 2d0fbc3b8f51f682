"""``ftc-ros benchmark``: the FTC suite, every law on the same seeded draws, a leaderboard."""

from __future__ import annotations

import multiprocessing
import shlex
import sys
from pathlib import Path

from ..studies.benchmark import compare, default_suite, load_suite, run_benchmark, write_outputs
from ..studies.gainsets import PRINTED, TUNED, entry_name, parse_entry, tuned_laws
from ..studies.runner import dask_client
from ..wire import jsonio
from .argtypes import integer, real, writable_dir
from .core_commands import add_engine_option, resolve_laws


def cmd_benchmark(args) -> int:
    """``ftc-ros benchmark``: load and check the suite, run it (local pool or Dask), write the
    leaderboard and the JSON; ``--json`` prints the JSON too. ``ftc-ros benchmark compare FILE...``:
    the leaderboard of results files, no run."""
    if args.what:
        if args.what[0] != "compare" or len(args.what) < 2:
            print("ftc-ros benchmark: the one subcommand is `compare FILE...` (results files: runs.csv)",
                  file=sys.stderr)
            return 2
        return _compare([Path(f) for f in args.what[1:]], args)
    suite_dir = Path(args.suite) if args.suite else default_suite()
    suite = load_suite(suite_dir, args.draws, args.duration, args.engine)   # every file checked before any run
    laws = entries(suite_dir, args.laws or ["all"], args.gains, suite[0].protocol is not None)
    writable_dir(args.out, "--out")   # before any run
    client = dask_client(args.scheduler) if args.scheduler else None
    draws = suite[0].study.runs
    total = len(suite) * len(laws) * draws
    print(f"benchmark {suite_dir.name}: {len(suite)} scenarios x {len(laws)} laws x {draws} draws = {total} "
          "runs", file=sys.stderr, flush=True)
    out = Path(args.out)
    result = run_benchmark(suite, laws, args.jobs, client, table=out / "runs.csv", suite_name=suite_dir.name)
    _write(result, out, args, runs=True)
    return 0


def entries(suite_dir: Path, names: list[str], gains: str, protocol: bool) -> list[str]:
    """The entries to run: each law at its printed gains and, with ``--gains tuned|both``, at the suite's tuned
    set where it has one (``LAW@tuned``, :mod:`ftc_ros.studies.gainsets`); ``LAW@tuned`` may be named too."""
    if names == ["all"]:   # every registered law, each at the gains asked for
        names = resolve_laws(names)
    named = [parse_entry(n) for n in names]
    laws = resolve_laws([law for law, _ in named])
    tuned = set(tuned_laws(suite_dir))
    out = []
    for law, (_, given) in zip(laws, named, strict=True):
        if given == PRINTED and gains in ("printed", "both"):
            out.append(law)
        if given == TUNED or gains == "tuned" or (gains == "both" and law in tuned):   # --gains tuned: every law,
            out.append(entry_name(law, TUNED))   # a scenario without its set refuses it and says why
    if any(parse_entry(e)[1] == TUNED for e in out) and not protocol:
        raise ValueError(f"{suite_dir}: tuned entries are for a suite with a protocol (suite-v3 on)")
    return list(dict.fromkeys(out))


def _compare(files: list[Path], args) -> int:
    """The leaderboard of results files (every file checked first)."""
    out = Path(args.out)
    writable_dir(args.out, "--out")
    _write(compare(files), out, args)
    return 0


def _write(result: dict, out: Path, args, runs: bool = False) -> None:
    command = "ftc-ros " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[1:] else "ftc-ros benchmark"
    write_outputs(result, out, command)
    where = f"runs: {out / 'runs.csv'}, " if runs else ""
    print(f"leaderboard: {out / 'leaderboard.md'} ({where}plots: ranks.png, mse.png, cd.png)", file=sys.stderr)
    if args.json:
        print(jsonio.dumps({k: v for k, v in result.items() if k != "runs"}))


def register(sub) -> None:
    """``ftc-ros benchmark`` and its options."""
    p = sub.add_parser("benchmark", help="the FTC benchmark: a suite of scenarios, every law, a leaderboard",
                       description="Run every law on every scenario of a suite, on the same seeded draws; per cell "
                                   "the failures (Wilson interval) and, over the runs that did not fail, the MSE "
                                   "with a 95 % bootstrap interval, peak error, settling time, RMS torque, chatter, "
                                   "time over the real limits and detection; paired ranks and tests per scenario, "
                                   "Friedman and Nemenyi overall, an absolute score under the suite's protocol. "
                                   "Writes leaderboard.md, benchmark.json, runs.csv (the results file: every run; a "
                                   "rerun resumes from it, `compare` reads it) and plots in --out.")
    p.add_argument("what", nargs="*", metavar="compare FILE", help="compare FILE...: the leaderboard of results files "
                                                              "(runs.csv of earlier --out directories), no run")
    p.add_argument("--suite", metavar="DIR", help="a directory of scenario files and its protocol.yaml (default: the "
                                                   "packaged suite-v3; suite-v1 and v2 beside it)")
    p.add_argument("--laws", nargs="+", help="laws to rank (default all registered: the paper's four, the "
                                             "baselines and the variants)")
    p.add_argument("--gains", choices=("printed", "tuned", "both"), default="both",
                   help="which gains each law runs: its printed (or packaged) ones, the suite's tuned set "
                        "(tuned/ROBOT/LAW.yaml, scripts/tune-suite: shown as LAW@tuned), or both where a set exists "
                        "(default both)")
    p.add_argument("--draws", type=integer(1, 100000), metavar="N", help="draws per scenario and law (default: the "
                                                                         "protocol's, 30 in suite-v3; 10 without one)")
    p.add_argument("--duration", type=real(hi=1e5), help="seconds of sim time per run (default: each scenario's; a "
                                                          "protocol pins it)")
    add_engine_option(p)
    p.add_argument("--out", default="benchmark-results", help="output directory (default benchmark-results)")
    p.add_argument("--json", action="store_true", help="print the cells and the ranking as JSON")
    p.add_argument("--jobs", type=integer(1, 1024), default=2 * multiprocessing.cpu_count(),
                   help="runs in parallel processes (default: twice the cores)")
    p.add_argument("--scheduler", metavar="URL", help="run on a Dask cluster (tcp://HOST:PORT)")
    p.set_defaults(func=cmd_benchmark)

"""``ftc-ros report BAG... [--json] [--plots DIR]``: Table 2 and Figures 3-5 from recorded bags."""

from __future__ import annotations

import sys
from pathlib import Path

from ..bag.reader import check_bag, read_run
from ..results import provenance
from ..results.report import write_report
from ..results.tables import metrics_markdown, table2_markdown
from ..wire import jsonio
from .argtypes import writable_dir


def cmd_report(args) -> int:
    """``ftc-ros report BAG...``: Table 2, figures and JSON from recorded bags; a lockstep bag with a hole
    refused unless ``--allow-gaps``."""
    if args.plots:
        writable_dir(args.plots, "--plots")
    for bag in args.bags:   # every file checked before any work: a bad one is one line, rc 2
        check_bag(bag)
    runs = {}
    for bag in args.bags:
        print(f"reading {bag} ...", file=sys.stderr, flush=True)
        run = read_run(bag)
        run.lost = run.check_complete(args.allow_gaps)   # a lockstep hole: refused (rc 2) unless allowed
        runs[run.law if run.law not in runs else f"{run.law} ({bag})"] = run
    summaries = [{**r.summary(), "lost": r.lost} for r in runs.values()]
    if args.plots:
        report = write_report(runs, summaries, Path(args.plots), "ftc_ros: runs read back from bags",
                              provenance.collect(sys.argv, program="ftc-ros", params_file=""))
        print(f"figures and {report} written", file=sys.stderr)
    if args.json:
        print(jsonio.dumps({"runs": summaries}))
        return 0
    engines = ", ".join(dict.fromkeys(r.engine for r in runs.values()))
    print(f"Table 2 (MSE, rad^2) from the bags, engine {engines}:")
    print(table2_markdown(summaries))
    print()
    print(metrics_markdown(summaries))
    return 0


def register(sub) -> None:
    p = sub.add_parser("report", help="Table 2 and Figures 3-5 from bags",
                       description="Table 2 and Figures 3-5 from recorded bags: each run titled by what ran (law "
                                   "switches and fault changes from the recorded /parameter_events, marked on "
                                   "every time axis), compared with the paper only when it is the paper's "
                                   "scenario, with the provenance the recorder stored.")
    p.add_argument("bags", nargs="+", metavar="BAG", help="bag directories or .mcap files")
    p.add_argument("--json", action="store_true", help="one JSON object, as in the interface contract")
    p.add_argument("--allow-gaps", action="store_true",
                   help="report a lockstep bag that misses messages (refused otherwise: exit 2, naming the topic, "
                        "the count and the first missing stamp)")
    p.add_argument("--plots", metavar="DIR", help="write the figures (PNG 300 dpi, PDF, SVG) and report.md into DIR")
    p.set_defaults(func=cmd_report)

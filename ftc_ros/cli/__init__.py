"""``ftc-ros``: the project's command line (simulate, sweep, bench; experiment, report, play, param, lifecycle).

Subcommands that need ROS import it lazily, so the in-process ones run without a ROS graph.
"""

from __future__ import annotations

import os
import sys

from ..run.signals import Terminated, exit_code, interrupt_on_terminate
from . import benchmark, core_commands, tune
from .argtypes import OneLineParser

ROS_COMMANDS = {
    "experiment": "ftc_ros.cli.experiment",
    "report": "ftc_ros.cli.report",
    "play": "ftc_ros.cli.play",
    "param": "ftc_ros.cli.param",
    "lifecycle": "ftc_ros.cli.lifecycle",
    "reindex": "ftc_ros.bag.reindex",
}


def build_parser() -> OneLineParser:
    """The ``ftc-ros`` parser with every subcommand registered."""
    parser = OneLineParser(prog="ftc-ros", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    core_commands.register(sub)
    tune.register(sub)
    benchmark.register(sub)
    for name, module in ROS_COMMANDS.items():
        try:
            mod = __import__(module, fromlist=["register"])
        except ImportError as exc:  # the command exists, but this install lacks what it needs
            p = sub.add_parser(name, help=f"(unavailable: {exc})", add_help=False)
            p.set_defaults(func=lambda args, exc=exc: _unavailable(exc), unavailable=True)
            continue
        mod.register(sub)
    return parser


def _unavailable(exc: Exception) -> int:
    print(f"ftc-ros: this command needs a module that is not installed: {exc}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    """``ftc-ros``: parse, run the subcommand; a bad value, file or bag is one line on stderr and exit code 2."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra and not getattr(args, "unavailable", False):   # an unavailable command says why, not this
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    interrupt_on_terminate()   # SIGTERM and SIGHUP stop a command as Ctrl-C does
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:   # `ftc-ros ... | head`: the reader left; quiet, as SIGPIPE would end a C tool
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # no second error at exit's flush
        return 141
    except (ValueError, OSError) as exc:   # a bad value, a missing file, a symlink loop, a full disk
        print(f"ftc-ros {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except ImportError as exc:   # an optional dependency, imported when first needed
        return _unavailable(exc)
    except KeyboardInterrupt as exc:
        why = f"stopped by {exc.args[0]}" if isinstance(exc, Terminated) else "interrupted"
        print(f"ftc-ros {args.command}: {why}", file=sys.stderr)
        return exit_code(exc)


if __name__ == "__main__":
    sys.exit(main())

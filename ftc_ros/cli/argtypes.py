"""Argument types that refuse a bad number at parse time, in one line (exit 2)."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose refusals are one line on stderr and exit code 2 (no usage dump:
    ``--help`` has it)."""

    def error(self, message: str):
        """A usage error as one line on stderr, exit code 2 (no usage dump)."""
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(2)


def integer(lo: int, hi: int | None = None) -> Callable[[str], int]:
    """An integer in [lo, hi]."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < lo or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"{value} is not in {lo}..{hi if hi is not None else 'inf'}")
        return value
    parse.__name__ = "integer"
    return parse


def real(lo: float = 0.0, strict: bool = True, hi: float = 1e9) -> Callable[[str], float]:
    """A finite number > lo (>= lo unless ``strict``) and <= hi."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value) or (value <= lo if strict else value < lo) or value > hi:
            raise argparse.ArgumentTypeError(f"{value:g} must be {'>' if strict else '>='} {lo:g} and <= {hi:g}")
        return value
    parse.__name__ = "real"
    return parse


def writable_dir(path: str, flag: str) -> None:
    """Refuse, before any work, an output directory that cannot be made or written (``--plots /proc/x``)."""
    import os
    import tempfile
    from pathlib import Path
    target = Path(path)
    if target.exists() and not target.is_dir():
        raise ValueError(f"{flag} {path} is a file, not a directory")
    try:
        target.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=target, prefix=".ftc_ros-write-check-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(f"{flag} {path}: cannot write there ({exc.strerror or exc})") from None

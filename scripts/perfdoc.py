"""docs/performance.md regenerated from one command (developer tooling: it builds git worktrees, so it
lives here, not in the installed package)::

    python scripts/perfdoc.py [--against REV] [--out docs/performance.md] [--minutes 10] [--realtime 60]

The page is the output of one run on one machine: the machine's own figures first (CPU, cores,
load, versions, and two reference speeds measured in the same run, a pure-Python loop and a
numpy operation on three numbers, so that a reader on a machine 3x faster or slower can scale
every row), then ``ftc-ros bench core`` of this checkout beside the same command at an older
commit (``--against REV``: a git worktree of REV with its own compiled step, run one after the
other on the same machine), then ``ftc-ros bench ros``. What the figures mean, against which
target, is written by hand in docs/performance-notes.md; this page is not edited by hand.
"""

from __future__ import annotations

import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from ftc_ros.cli.bench_ros import memory_rows, run_ros_bench
from ftc_ros.run.bench import run_core_bench

NOTES = "performance-notes.md"


def reference_speeds() -> dict[str, float]:
    """Two speeds of this machine, measured now: ns per iteration of a pure-Python loop with one
    float add, and ns per ``np.add`` of two 3-element arrays (the laws' typical operation)."""
    def best(fn, count: int) -> float:
        out = float("inf")
        for _ in range(5):
            started = time.perf_counter()
            fn(count)
            out = min(out, (time.perf_counter() - started) / count)
        return out * 1e9

    def loop(count: int) -> None:
        x = 0.0
        for _ in range(count):
            x += 1.0

    a, b = np.ones(3), np.ones(3)

    def small(count: int) -> None:
        for _ in range(count):
            np.add(a, b)
    return {"python_loop_ns": best(loop, 200_000), "numpy_small_op_ns": best(small, 100_000)}


def in_machine_units(markdown: str, numpy_op_ns: float) -> str:
    """The ``| item | us per call |`` table of ``bench core`` with a column beside: each row in units
    of this run's ``np.add`` of two 3-element arrays (a figure another machine can compare)."""
    out, inside = [], False
    for line in markdown.splitlines():
        if line.startswith("| item | us per call |"):
            inside = True
            out.append(line + " in `np.add` of this run |")
            continue
        if inside and line.startswith("| ---"):
            out.append(line + " --- |")
            continue
        if inside and line.startswith("|"):
            value = table_values(line)
            number = next(iter(value.values()), None)
            out.append(line + (f" {number * 1e3 / numpy_op_ns:,.0f} |" if number is not None else " |"))
            continue
        inside = False
        out.append(line)
    return "\n".join(out)


def machine_lines(speeds: dict[str, float] | None = None) -> list[str]:
    """What this machine is, in a few lines (CPU model, cores, memory, load, versions, reference speeds)."""
    cpu = next((line.split(":", 1)[1].strip() for line in _read("/proc/cpuinfo").splitlines()
                if line.startswith("model name")), platform.processor() or platform.machine())
    memory = next((line.split()[1] for line in _read("/proc/meminfo").splitlines() if line.startswith("MemTotal")), "")
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    import pinocchio
    speeds = speeds or reference_speeds()
    return [f"- CPU: {cpu}; {os.cpu_count()} cores; {int(memory) / 2**20:.0f} GiB" if memory else f"- CPU: {cpu}",
            f"- load average at the start: {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} (1 / 5 / 15 min)",
            f"- Python {platform.python_version()}, numpy {np.__version__}, Pinocchio {pinocchio.__version__}",
            f"- the compiled plant step: {compiled_step_line()}",
            f"- reference speeds, this run: a pure-Python loop iteration {speeds['python_loop_ns']:.1f} ns, "
            f"`np.add` of two 3-element arrays {speeds['numpy_small_op_ns']:.0f} ns (scale the rows below by "
            "these to compare with another machine)"]


def compiled_step_line() -> str:
    """Whether the compiled step is loaded, and how many runs of a batch its serial engine steps at once."""
    from ..native import backend, batch_lanes
    if backend() != "native":
        return "not built (the plant integrates in numpy)"
    lanes = batch_lanes()
    return ("loaded; the serial engine steps a batch " + (f"{lanes} runs per vector instruction" if lanes > 1
                                                            else "row by row (this CPU lacks the lanes' instructions)"))


def _read(path: str) -> str:
    try:
        return Path(path).read_text()
    except OSError:
        return ""


def table_values(markdown: str) -> dict[str, float]:
    """``{first cell: first number}`` of every table row whose second cell is a number."""
    out = {}
    for line in markdown.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 2 and not set(cells[0]) <= {"-", " "}:
            number = re.fullmatch(r"[-+]?[\d,]*\.?\d+(e[-+]?\d+)?", cells[1].replace("x", ""))
            if number:
                out[cells[0]] = float(cells[1].replace(",", "").replace("x", ""))
    return out


def core_at(rev: str, duration: float, repeat: int) -> str:
    """``ftc-ros bench core`` of commit ``rev`` (a worktree of this repository, its compiled step built)."""
    repo = Path(__file__).resolve().parents[2]
    with tempfile.TemporaryDirectory(prefix="ftc_ros_perf_") as tmp:
        tree = Path(tmp) / "tree"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), rev], cwd=repo, check=True,
                       capture_output=True, text=True)
        try:
            env = {**os.environ, "PYTHONPATH": str(tree)}
            subprocess.run([sys.executable, "-m", "ftc_ros.native"], cwd=tree, env=env, check=True,
                           capture_output=True, text=True)
            res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "bench", "core", "--duration", f"{duration:g}",
                                  "--repeat", str(repeat)], cwd=tree, env=env, capture_output=True, text=True)
            if res.returncode != 0:
                raise RuntimeError(f"ftc-ros bench core at {rev} failed:\n{res.stderr[-2000:]}")
            return res.stdout
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=repo, capture_output=True)


def comparison(old: str, new: str, rev: str, head: str) -> list[str]:
    """Rows present in both outputs: the old figure, the new one, and new / old."""
    a, b = table_values(old), table_values(new)
    rows = [f"| row of `ftc-ros bench core` | `{rev}` | `{head}` | now / before |", "| --- | --- | --- | --- |"]
    for key, value in b.items():
        if key in a and a[key] != 0:
            rows.append(f"| {key} | {a[key]:,.2f} | {value:,.2f} | {value / a[key]:.2f} |")
    return rows


def _head() -> str:
    repo = Path(__file__).resolve().parents[2]
    res = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=repo, capture_output=True, text=True)
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=repo, capture_output=True,
                           text=True).stdout.strip()
    return (res.stdout.strip() or "this checkout") + (" + uncommitted changes" if dirty else "")


def write_doc(out: Path, against: str | None, duration: float, repeat: int, realtime: float,
              memory_minutes: float = 10.0) -> Path:
    """Run everything and write the page; returns its path."""
    command = "python scripts/perfdoc.py" + (f" --against {against}" if against else "") + (
        f" --out {out}" if str(out) != "docs/performance.md" else "")
    started = datetime.now(UTC)
    head = _head()
    lines = ["# Performance", "",
             f"Generated by `{command}` on {started:%Y-%m-%d %H:%M} UTC at `{head}`: every figure on this page "
             "comes from that one command on the machine below, and the page is not edited by hand. What "
             f"the figures mean, against which target, and what bounds them: [{NOTES}]({NOTES}).", "",
             "## The machine", ""]
    speeds = reference_speeds()
    lines += [*machine_lines(speeds), ""]
    core = run_core_bench(duration=duration, repeat=repeat)
    lines += ["## The core (one process): `ftc-ros bench core`", "",
              in_machine_units(core, speeds["numpy_small_op_ns"]), ""]
    if against:
        old = core_at(against, duration, repeat)
        lines += [f"## Side by side: `{against}` and `{head}`", "",
                  f"`ftc-ros bench core` of commit `{against}` (a worktree, its compiled step built), run right after "
                  "the one above on the same machine; rows both versions print.", "",
                  *comparison(old, core, against, head), ""]
    if realtime >= 0:
        plot = out.with_name("performance-realtime.png")
        lines += ["## The ROS graph: `ftc-ros bench ros`", "",
                  run_ros_bench(realtime_s=realtime, plot=plot if realtime > 0 else None), ""]
    if memory_minutes > 0:
        lines += ["## Memory over a long run: `ftc-ros bench memory`", "",
                  "Every node's resident memory over a realtime run with the recorder, from the end of the first "
                  "minute (imports, discovery, the first chunks) to the end: no node may hold per-message state "
                  "for the whole run.", "", *memory_rows(memory_minutes * 60.0), ""]
    elapsed = (datetime.now(UTC) - started).total_seconds()
    lines += [f"The command took {elapsed / 60:.1f} min."]
    out.write_text("\n".join(lines) + "\n")
    return out


def main() -> int:
    """The command line: run everything and write the page."""
    import argparse
    p = argparse.ArgumentParser(description="Regenerate docs/performance.md from one run on this machine.")
    p.add_argument("--out", default="docs/performance.md", help="the page to write")
    p.add_argument("--against", metavar="REV", help="also run `ftc-ros bench core` at this commit (a git worktree)")
    p.add_argument("--duration", type=float, default=20.0, help="scenario length for the steps/s figure")
    p.add_argument("--repeat", type=int, default=2000, help="steps timed per micro-benchmark")
    p.add_argument("--realtime", type=float, default=60.0, help="seconds of the realtime run (0: skip)")
    p.add_argument("--minutes", type=float, default=10.0, help="minutes of the memory run (0: skip)")
    args = p.parse_args()
    path = write_doc(Path(args.out), args.against, args.duration, args.repeat, args.realtime, args.minutes)
    print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

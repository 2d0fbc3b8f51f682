"""Running a study: a local process pool or a Dask cluster, a tidy table with resume, summaries, plots.

The table (CSV, or Parquet with pyarrow for a ``.parquet`` name) holds one row per run; a run whose
id is already in it is not run again, so an interrupted study resumes where it stopped. Rows are
appended as they finish (CSV) so nothing finished is lost to an interruption.
"""

from __future__ import annotations

import csv
import gzip
import json
import math
import multiprocessing
import sys
import threading
import time
from pathlib import Path
from typing import Any

from ..laws import LAW_TITLES
from ..run.batch import BATCH_SIZE, groups
from ..run.executor import execute
from ..wire import jsonio
from .study import Study, run_id, run_many, settings_columns, study_size, summary_by_law

SCHEDULER_TIMEOUT_S = 5.0   # the connect; the whole handshake gets 5 s more


def read_table(path: Path) -> list[dict[str, Any]]:
    """The rows already in the table (none when there is no file)."""
    if not path.exists():
        return []
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq
        return pq.read_table(path).to_pylist()
    opener = gzip.open if path.name.endswith(".gz") else open   # a published results file is compressed
    with opener(path, "rt", newline="") as f:
        return [_typed(r) for r in csv.DictReader(f)]


TEXT_COLUMNS = ("id", "law", "worker", "error", "settings", "robot", "events", "scenario", "protocol", "suite",
                "gains_digest", "commit", "package_version", "failed_reason")


def _typed(row: dict[str, str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in row.items():
        if k in TEXT_COLUMNS:   # an id of hex digits only is still an id, not a number
            out[k] = v
        elif v in ("True", "False"):
            out[k] = v == "True"
        elif v == "":   # a metric a run does not define (never settled, no onset): written empty
            out[k] = None
        else:
            try:
                out[k] = int(v) if v.lstrip("-").isdigit() else float(v)
            except (TypeError, ValueError):
                out[k] = v
    return out


def write_table(path: Path, rows: list[dict[str, Any]]) -> None:
    """All rows, columns in first-seen order (missing values empty / null)."""
    columns = list(dict.fromkeys(c for r in rows for c in r))
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq
        pq.write_table(pa.Table.from_pylist([{c: r.get(c) for c in columns} for r in rows]), path)
        return
    tmp = path.with_suffix(path.suffix + ".tmp")
    opener = gzip.open if path.name.endswith(".gz") else open
    with opener(tmp, "wt", newline="") as f:
        writer = csv.DictWriter(f, columns)
        writer.writeheader()
        writer.writerows(rows)
    tmp.replace(path)


class Progress:
    """tqdm when installed, else a line on stderr every few per cent."""

    def __init__(self, total: int, label: str):
        self.total, self.done, self.label = total, 0, label
        try:
            from tqdm import tqdm
            self.bar = tqdm(total=total, desc=label, unit="run", file=sys.stderr)
        except ImportError:
            self.bar = None

    def step(self) -> None:
        self.done += 1
        if self.bar is not None:
            self.bar.update(1)
        elif self.done == self.total or self.done % max(1, self.total // 20) == 0:
            print(f"{self.label}: {self.done}/{self.total} runs", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def dask_client(address: str):
    """A client of the Dask scheduler at ``address``. Unreachable, or answered by something that is not
    a Dask scheduler (an HTTP server, say): one clear error within :data:`SCHEDULER_TIMEOUT_S` + 5 s."""
    try:
        from distributed import Client
    except ImportError:
        raise ValueError("--scheduler needs the dask[distributed] package (./scripts/setup-venv installs it)") from None
    found: dict[str, Any] = {}

    def connect() -> None:   # in a thread: a peer that accepts but never answers the handshake cannot hang us
        try:
            found["client"] = Client(address, timeout=SCHEDULER_TIMEOUT_S)
        except BaseException as exc:  # noqa: BLE001 - any failure of the handshake is the same answer
            found["error"] = exc
    thread = threading.Thread(target=connect, daemon=True, name="dask-connect")
    thread.start()
    thread.join(SCHEDULER_TIMEOUT_S + 5.0)
    if "client" in found:
        return found["client"]
    why = found.get("error")
    what = (f"{type(why).__name__}: {str(why).splitlines()[0][:200] if str(why) else ''}" if why is not None
            else "something accepts connections there but does not answer as a Dask scheduler")
    raise ValueError(f"no Dask scheduler at {address} within {SCHEDULER_TIMEOUT_S + 5.0:g} s ({what})")


def run_study(study: Study, base: dict[str, Any], table: Path, jobs: int = 0,
              scheduler: str | None = None) -> list[dict[str, Any]]:
    """Every configuration of ``study`` not yet in ``table`` (process pool, or Dask at ``scheduler``)."""
    rows = read_table(table)
    settings = settings_columns(base)
    other = [r for r in rows if r.get("settings") != settings["settings"]]
    if other:   # resume never mixes runs of different settings into one table and its summaries
        r = other[0]
        keys = ("duration", "control_period", "robot", "events")
        differ = [f"{k} {r.get(k)!r} there, {settings[k]!r} now" for k in keys if str(r.get(k)) != str(settings[k])]
        raise ValueError(f"{table} holds {len(other)} runs made with other settings ("
                         f"{'; '.join(differ) or 'other overrides or parameter file values'}); give another --out, "
                         "or remove the table to start over")
    same_study(study, table)
    have = {r["id"] for r in rows}
    print(f"preparing {study_size(study):,} runs ...", file=sys.stderr, flush=True)
    configurations = study.configurations()
    todo = [c for c in configurations if run_id(c, base) not in have]
    if len(todo) < len(configurations):
        print(f"resuming: {len(configurations) - len(todo)} runs already in {table}", file=sys.stderr)
    if not todo:
        return rows
    client = dask_client(scheduler) if scheduler else None   # unreachable: said before anything runs
    laws = f"{len(study.laws)} law{'s' if len(study.laws) != 1 else ''}"
    progress = Progress(len(todo), f"study ({laws})")
    try:
        for row in _execute(todo, base, jobs, client):
            rows.append(row)
            progress.step()
            if table.suffix != ".parquet" and len(rows) % 20 == 0:
                write_table(table, rows)   # keep what finished
    finally:
        progress.close()
        write_table(table, rows)
    return rows


#: What makes a study the same one across reruns into one --out (its laws may differ: each law's runs
#: stand alone, on the same draws, so adding or narrowing laws is what a resume is for).
STUDY_KEYS = ("runs", "seed", "grid", "random", "settings", "params_file")


def same_study(study: Study, table: Path) -> None:
    """Refuse to add a changed study's rows to a table of another (naming what differs); the first
    run writes the study's definition beside the table (``<table>.study.json``)."""
    manifest = table.with_name(table.name + ".study.json")
    now = json.loads(jsonio.dumps({k: getattr(study, k) for k in STUDY_KEYS}))
    if manifest.is_file():
        before = json.loads(manifest.read_text())
        differ = [f"{k}: {before.get(k)!r} there, {now[k]!r} now" for k in STUDY_KEYS if before.get(k) != now[k]]
        if differ:
            raise ValueError(f"{table.parent} holds another study ({'; '.join(differ)}); give another --out, or "
                             "remove it to start over")
    else:
        manifest.parent.mkdir(parents=True, exist_ok=True)
        manifest.write_text(jsonio.dumps(now))


def _execute(todo, base, jobs, client):
    """Each configuration's row as its batch finishes (:func:`ftc_ros.run.executor.execute`: here, a local
    pool or Dask; a task is a batch of configurations of one law, :func:`batches`)."""
    try:
        for _, rows in execute(run_many, [(base, chunk) for chunk in batches(todo, jobs)], jobs, client):
            yield from rows
    finally:
        if client is not None:
            client.close()


def batches(configs: list[dict[str, Any]], jobs: int = 0, size: int = BATCH_SIZE) -> list[list[dict[str, Any]]]:
    """Configurations cut into tasks: the runs of one law together (a batch needs one law; the core
    splits a task further where runs differ in more, :func:`ftc_ros.run.batch.batch_key`), at most
    ``size`` per task, and small enough that ``jobs`` workers all have work."""
    workers = jobs or multiprocessing.cpu_count()
    size = max(1, min(size, -(-len(configs) // max(1, workers))))
    return [[configs[i] for i in group] for group in groups([c["law"] for c in configs], size)]


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    """Per law: runs, diverged, and the sum over joints of the MSE: mean, median, p95, worst."""
    lines = ["| law | runs | diverged | MSE sum: mean | median | 95th percentile | worst |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for s in summary_by_law(rows):
        m = s.get("mse_sum", {})
        fmt = lambda v: "n/a" if v is None or not math.isfinite(v) else f"{v:.3e}"  # noqa: E731
        lines.append(f"| {s['law']} | {s['runs']} | {s['diverged']} | {fmt(m.get('mean'))} | {fmt(m.get('median'))} | "
                     f"{fmt(m.get('p95'))} | {fmt(m.get('worst'))} |")
    return "\n".join(lines)


def plot_study(rows: list[dict[str, Any]], study: Study, out_dir: Path) -> list[Path]:
    """Box plots of each joint's MSE per law (log scale) and, for a 2-D grid, a heatmap per law with its
    values written in; laws by their display names, as the tables name them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    out_dir.mkdir(parents=True, exist_ok=True)
    ok = [r for r in rows if not r.get("error")]
    joints = [c[4:] for c in (ok[0] if ok else {}) if c.startswith("mse.")]
    paths = []
    if joints:
        laws = list(dict.fromkeys(r["law"] for r in ok))
        fig, axes = plt.subplots(1, len(joints), figsize=(4 * len(joints), 3.6), squeeze=False, sharey=True)
        for ax, j in zip(axes[0], joints):
            data = [[r[f"mse.{j}"] for r in ok if r["law"] == law and r[f"mse.{j}"] > 0] for law in laws]
            ax.boxplot(data, tick_labels=[LAW_TITLES.get(law, law) for law in laws], whis=(5, 95), showfliers=True)
            ax.set_yscale("log")
            ax.set_title(f"MSE {j} [rad^2]")
            ax.tick_params(axis="x", rotation=30)
            ax.grid(alpha=0.3, which="both", lw=0.4)
        fig.suptitle(f"{len(ok)} runs; whiskers 5-95 %", fontsize=9)
        fig.tight_layout()
        paths.append(out_dir / "study_mse_box.png")
        fig.savefig(paths[-1], dpi=200)
        plt.close(fig)
    if len(study.grid) == 2 and ok:
        (xn, xs), (yn, ys) = study.grid.items()
        for law in dict.fromkeys(r["law"] for r in ok):
            z = np.full((len(ys), len(xs)), np.nan)
            for r in ok:
                if r["law"] == law:
                    i, j = ys.index(_value(r[f"p.{yn}"])), xs.index(_value(r[f"p.{xn}"]))
                    z[i, j] = np.nanmean([z[i, j], r["mse_sum"]]) if np.isfinite(z[i, j]) else r["mse_sum"]
            fig, ax = plt.subplots(figsize=(5, 4))
            im = ax.imshow(np.log10(z), origin="lower", aspect="auto", cmap="viridis")
            ax.set_xticks(range(len(xs)), [str(v) for v in xs])
            ax.set_yticks(range(len(ys)), [str(v) for v in ys])
            ax.set_xlabel(xn)
            ax.set_ylabel(yn)
            fig.colorbar(im, ax=ax).set_label("log10 MSE sum [rad^2]")
            for (i, j), value in np.ndenumerate(z):
                if np.isfinite(value):
                    light = im.norm(np.log10(value)) > 0.6   # viridis is light at its top
                    ax.text(j, i, f"{value:.1e}", ha="center", va="center", fontsize=7,
                            color="black" if light else "white")
            ax.set_title(LAW_TITLES.get(law, law))
            fig.tight_layout()
            paths.append(out_dir / f"study_heatmap_{law}.png")
            fig.savefig(paths[-1], dpi=200)
            plt.close(fig)
    return paths


def _value(v):
    return json.loads(v) if isinstance(v, str) and v.startswith("[") else v


def wall_summary(rows: list[dict[str, Any]], started: float) -> str:
    """Wall time and runs per second of a study, per worker."""
    busy = sum(float(r.get("wall_time_s") or 0) for r in rows)
    return (f"{len(rows)} runs, {busy:.0f} s of the workers' wall time summed over the runs, "
            f"{time.monotonic() - started:.0f} s wall")

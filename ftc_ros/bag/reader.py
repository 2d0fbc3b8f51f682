"""Read a run back from a bag: the time series behind Table 2 and Figures 3-5.

The bag is read with the plain ``mcap`` reader and decoded with ``mcap_ros2`` (no rclpy), so
the report runs on any machine with the ``sim`` extras.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from ..messages import reference_samples
from ..metrics import RunSeries
from ..timebase import stamp_ns
from ..topics import SIGNAL_TOPICS

NS = 1_000_000_000
TOPIC_TO_SIGNAL = {f"/controller/{v}": k for k, v in SIGNAL_TOPICS.items()}
MCAP_MAGIC = b"\x89MCAP0\r\n"


class BagError(ValueError):
    """A bag that cannot be read as it is, with what is wrong and what to do."""


def check_bag(bag: str | Path):
    """The summary of a complete MCAP file, or :class:`BagError` saying what is wrong.

    A file that starts like MCAP but has no summary is an unfinished recording (a recorder that
    was killed, a full disk): ``ftc-ros reindex`` rebuilds what it lacks from what is on disk.
    """
    path = mcap_path(bag)
    size = path.stat().st_size
    if size == 0:
        raise BagError(f"{path}: empty file (0 bytes): nothing was recorded")
    with open(path, "rb") as f:
        if f.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            raise BagError(f"{path}: not an MCAP file (it does not start with the MCAP magic bytes)")
        f.seek(0)
        try:
            summary = make_reader(f).get_summary()
        except (McapError, ValueError, EOFError, OSError) as exc:
            summary, why = None, f" ({type(exc).__name__})"
        else:
            why = ""
    if summary is None:
        where = path.parent if path.parent.name and path.name.startswith(path.parent.name) else path
        raise BagError(f"{path}: an unfinished recording, without summary and index{why} (a killed recorder or "
                       f"a full disk); rebuild them with: ftc-ros reindex {where}")
    return summary


def mcap_path(bag: str | Path) -> Path:
    """A bag directory (with ``*.mcap`` inside) or an ``.mcap`` file."""
    bag = Path(bag)
    if bag.is_dir():
        files = sorted(bag.glob("*.mcap"))
        if not files:
            raise FileNotFoundError(f"no .mcap file in bag directory {bag}")
        return files[0]
    if not bag.is_file():
        raise FileNotFoundError(f"bag not found: {bag}")
    return bag


def read_metadata(bag: str | Path) -> dict[str, dict[str, str]]:
    """All MCAP metadata records, name -> {key: value}."""
    check_bag(bag)
    with open(mcap_path(bag), "rb") as f:
        return {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}


@dataclass
class BagRun(RunSeries):
    """A run from a bag; arrays shaped like :class:`~ftc_ros.simulator.SimResult`'s."""

    source: str
    law: str
    joint_names: list[str]
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_ref: np.ndarray
    effort: np.ndarray
    fault_onset: float | None
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    signal_times: dict[str, np.ndarray] = field(default_factory=dict)
    metadata: dict = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)

    def summary(self, source: str | None = None) -> dict:
        return super().summary(source or self.source)


def _reorder(names, values, order):
    idx = {n: i for i, n in enumerate(names)}
    return [values[idx[n]] for n in order]


def read_run(bag: str | Path) -> BagRun:
    """Decode /joint_states, /reference and /controller/* of a bag into a :class:`BagRun`."""
    path = mcap_path(bag)
    meta = read_metadata(path)
    states: dict[int, tuple] = {}
    ref: dict[int, list] = {}
    sig: dict[str, dict[int, list]] = defaultdict(dict)
    counts: dict[str, int] = defaultdict(int)
    names: list[str] | None = None
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, channel, _, msg in reader.iter_decoded_messages(
                topics=["/joint_states", "/reference", *TOPIC_TO_SIGNAL]):
            counts[channel.topic] += 1
            if channel.topic == "/joint_states":
                names = names or list(msg.name)
                states[stamp_ns(msg.header.stamp)] = (_reorder(msg.name, msg.position, names),
                                              _reorder(msg.name, msg.velocity, names),
                                              _reorder(msg.name, msg.effort, names))
            elif channel.topic == "/reference":
                for p in reference_samples(msg):
                    ref[p.t_ns] = (p.joint_names, p.positions)
            else:
                sig[TOPIC_TO_SIGNAL[channel.topic]][stamp_ns(msg.header.stamp)] = list(msg.position)
    if not states:
        raise ValueError(f"{path}: no /joint_states messages")
    stamps = sorted(states)
    missing = [s for s in stamps if s not in ref]
    if missing:
        raise ValueError(f"{path}: /reference has no sample for {len(missing)} of {len(stamps)} states "
                         f"(first at t={missing[0] / NS:g} s)")
    arr = lambda i: np.array([states[s][i] for s in stamps])  # noqa: E731
    q_ref = np.array([_reorder(ref[s][0], ref[s][1], names) for s in stamps])
    signals, signal_times = {}, {}
    n = len(names)
    for key, series in sig.items():
        ts = sorted(series)
        values = np.array([series[s] for s in ts])
        signals[key] = values.reshape(len(ts), n, -1) if key == "weights" else values
        signal_times[key] = np.array(ts) / NS
    params = yaml.safe_load(meta.get("ftc_ros", {}).get("parameters/plant", "") or "{}") or {}
    onset = float(params["fault.onset"]) if params.get("fault.enabled") else None
    law = meta.get("ftc_ros", {}).get("control_law", "unknown")
    return BagRun(str(bag), law, names, np.array(stamps) / NS, arr(0), arr(1), q_ref, arr(2), onset,
                  signals, signal_times, meta, dict(counts))

"""Read a run back from a bag: the time series behind Table 2 and Figures 3-5.

The bag is read with the plain ``mcap`` reader and decoded with the nodes' own CDR decoders
(:mod:`ftc_ros.wire.cdr`, no rclpy), so the report runs on any machine with the ``sim`` extras.
"""

from __future__ import annotations

import json
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader

from ..run.series import RunSeries
from ..wire.cdr import CdrError, parse_joint_state, parse_joint_trajectory
from ..wire.messages import ReferenceBook, order_by_name
from ..wire.timebase import ns_to_seconds
from ..wire.topics import DERIVED_TOPICS, SIGNAL_TOPICS
from .completeness import STAMPED, Tally, disagreement, holes, run_completeness, run_status_values

TOPIC_TO_SIGNAL = {f"/controller/{v}": k for k, v in SIGNAL_TOPICS.items()}
MCAP_MAGIC = b"\x89MCAP0\r\n"


class BagError(ValueError):
    """A bag that cannot be read as it is, with what is wrong and what to do."""


def check_bag(bag: str | Path):
    """The summary of a complete MCAP file, or :class:`BagError` saying what is wrong.

    A file that starts like MCAP but has no summary is an unfinished recording (a recorder that
    was killed, a full disk): ``ftc-ros reindex`` rebuilds what it lacks from what is on disk.
    """
    files = bag_files(bag)
    for path in files[1:]:   # every split checked; the first one's summary returned
        check_bag(path)
    path = files[0]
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


def bag_files(bag: str | Path) -> list[Path]:
    """The MCAP files of a bag, in order: an ``.mcap`` file, or a bag directory read through its
    ``metadata.yaml`` file list (splits in the order listed; a file there that the list does not name
    is refused). A directory without metadata.yaml (a killed recording) holds one file."""
    bag = Path(bag)
    if bag.is_file():
        return [bag]
    if not bag.is_dir():
        raise FileNotFoundError(f"bag not found: {bag}")
    files = sorted(bag.glob("*.mcap"))
    meta = bag / "metadata.yaml"
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            listed = [bag / name for name in info["relative_file_paths"]]
        except (yaml.YAMLError, KeyError, TypeError) as exc:
            raise BagError(f"{meta}: not a rosbag2 metadata file ({type(exc).__name__}: {exc}); rebuild it with: "
                           f"ftc-ros reindex {bag}") from None
        missing = [p.name for p in listed if not p.is_file()]
        if missing:
            raise BagError(f"{bag}: metadata.yaml lists {', '.join(missing)}, which is not there")
        extra = [f.name for f in files if f not in listed]
        if extra:
            raise BagError(f"{bag}: {', '.join(extra)} is in the bag directory but not in its metadata.yaml "
                           "(a file of another recording?): refused")
        if not listed:
            raise BagError(f"{meta}: lists no file")
        return listed
    if not files:
        raise FileNotFoundError(f"no .mcap file in bag directory {bag}")
    if len(files) > 1:
        raise BagError(f"{bag}: {len(files)} .mcap files and no metadata.yaml to say their order")
    return files


def mcap_path(bag: str | Path) -> Path:
    """The one MCAP file of a bag (a bag split into several files is refused: give one of them)."""
    files = bag_files(bag)
    if len(files) > 1:
        raise BagError(f"{bag}: a bag split into {len(files)} files; this command reads one file (give its path)")
    return files[0]


def iter_messages(bag: str | Path, topics: list[str] | None = None):
    """(schema, channel, message) of every file of the bag, file by file in order, each in log-time order."""
    for path in bag_files(bag):
        with open(path, "rb") as f:
            yield from make_reader(f).iter_messages(topics=topics, log_time_order=True)


def topic_counts(bag: str | Path) -> dict[str, int]:
    """Messages per topic, from each file's summary (the statistics the MCAP writer counted as it wrote)."""
    out: dict[str, int] = defaultdict(int)
    for path in bag_files(bag):
        with open(path, "rb") as f:
            summary = make_reader(f).get_summary()
        if summary is None or summary.statistics is None:
            continue
        for cid, count in summary.statistics.channel_message_counts.items():
            if cid in summary.channels:
                out[summary.channels[cid].topic] += count
    return dict(out)


def read_metadata(bag: str | Path) -> dict[str, dict[str, str]]:
    """All MCAP metadata records, name -> {key: value}."""
    check_bag(bag)
    out: dict[str, dict[str, str]] = {}
    for path in bag_files(bag):   # a later split's record of a name wins (the recorder rewrites it)
        with open(path, "rb") as f:
            out.update({m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()})
    return out


@dataclass
class BagRun(RunSeries):
    """A run from a bag; arrays shaped like :class:`~ftc_ros.run.simulator.SimResult`'s."""

    source: str
    law: str
    joint_names: list[str]
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_ref: np.ndarray
    tau_delivered: np.ndarray   # /joint_states effort: the torque the actuators delivered (SimResult's name)
    fault_onset: float | None
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    signal_times: dict[str, np.ndarray] = field(default_factory=dict)
    metadata: dict = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    events: list = field(default_factory=list)
    lost: list = field(default_factory=list)   # what the bag misses (check_complete), for the table's notes
    recount: dict = field(default_factory=dict)   # completeness counted from the messages (run_completeness)
    detections: list = field(default_factory=list)   # the controller's, from /controller/diagnostics

    @property
    def provenance(self) -> dict:
        """What made the run (:mod:`ftc_ros.results.provenance`), as the recorder stored it."""
        return yaml.safe_load(self.metadata.get("ftc_ros", {}).get("provenance", "") or "{}") or {}

    @property
    def engine(self) -> str:
        """The plant's engine as the bag stored it ("unknown" for a bag from before it was recorded)."""
        return str(self.params.get("engine", "unknown"))

    @property
    def effort(self) -> np.ndarray:
        """The recorded /joint_states effort (the name of the message field): :attr:`tau_delivered`."""
        return self.tau_delivered

    @property
    def stored_completeness(self) -> dict | None:
        """Expected against recorded per topic as the recorder stored it (None: not stored, e.g. a killed
        recorder's bag); :meth:`check_complete` checks it against the messages, never trusts it."""
        text = self.metadata.get("ftc_ros", {}).get("completeness")
        return json.loads(text) if text else None

    @property
    def completeness(self) -> dict:
        """Expected against recorded per topic, counted from the bag's own messages."""
        return self.recount

    def summary(self, source: str | None = None) -> dict:
        """The run as JSON (the contract's shape): Table 2's MSE and errors, events, detections, completeness and
        whether it compares with the paper."""
        out = super().summary(source or self.source)
        out["completeness"] = self.completeness
        return out

    def run_duration(self) -> float:
        """The plant's ``duration`` (its last value, when an event changed it; 0: until stopped)."""
        duration = float(self.params.get("duration") or 0.0)
        for e in self.events:
            if e["node"] == "/plant" and e["name"] == "duration":
                duration = float(e["value"])
        return duration

    def check_complete(self, allow_gaps: bool = False) -> list[str]:
        """What the bag misses, for the table's notes. Refused (:class:`BagError`): a bag whose stored
        completeness record disagrees with its messages (changed after recording), and, unless
        ``allow_gaps``, a bag that ends before its run did (killed, truncated, a full disk) or a lockstep
        bag with a hole."""
        stored = self.stored_completeness
        differ = disagreement(stored, self.recount) if stored is not None else []
        if differ:
            raise BagError(f"{self.source}: its completeness record does not match its messages "
                           f"({'; '.join(differ[:3])}): the bag was changed after it was recorded; not reported")
        lost = holes(self.recount)
        duration, period = self.run_duration(), float(self.params.get("control_period") or 0.001)
        if duration > 0 and self.t[-1] < duration - period / 2:
            short = f"the bag holds {self.t[-1]:.3f} of {duration:.3f} s of the run"
            if not allow_gaps:
                raise BagError(f"{self.source}: {short}: it ended before its run did (a killed recorder, a truncated "
                               "file or a full disk); --allow-gaps reports it anyway")
            lost.append(short)
        if lost and self.recount.get("mode") == "lockstep" and not allow_gaps:
            raise BagError(f"{self.source}: a lockstep bag with a hole: {'; '.join(lost)} (every message of a "
                           "lockstep run should be there; --allow-gaps reports it anyway)")
        return lost


def read_run(bag: str | Path) -> BagRun:
    """Decode /joint_states, /reference and /controller/* of a bag into a :class:`BagRun` (with the
    nodes' own CDR decoders, :mod:`ftc_ros.wire.cdr`)."""
    path = Path(bag)
    meta = read_metadata(path)
    states: dict[int, tuple] = {}
    windows = []
    sig: dict[str, dict[int, np.ndarray]] = defaultdict(dict)
    counts: dict[str, int] = defaultdict(int)
    names: list[str] | None = None
    events: list[dict] = []
    truth: dict[int, tuple] = {}   # /plant/true_joint_states (recorded when sensor.* is on)
    declared: dict[str, dict] = {}   # node -> values declared at its start (its initial parameters)
    plant_pending: list = []   # /plant parameter events waiting for the state they act on
    # completeness counted again from the file: the stamps of the topics whose count is known, from
    # their messages; every other topic's count from the files' summaries (the derived /tf is not read)
    tally, last_status = Tally(), None
    wanted = {"/joint_states", "/plant/true_joint_states", "/reference", "/parameter_events", *TOPIC_TO_SIGNAL}
    read = wanted | set(STAMPED) | {"/fault_status"}
    found: dict[tuple, dict] = {}   # the controller's detections, over every /controller/diagnostics message
    for topic, count in topic_counts(path).items():
        if topic not in read and topic not in DERIVED_TOPICS:
            tally.messages[topic] = count
    # one pass over every split of the bag, in order
    for schema, channel, message in iter_messages(path, sorted(read | {DIAGNOSTICS})):
        if channel.topic == DIAGNOSTICS:   # read for the detections; its count is the summaries' (above)
            for d in detections_in(decode(schema, message.data)):
                found.setdefault((d["joint"], d["t"], d["source"]), d)
            continue
        tally.add(channel.topic, message.data)
        if channel.topic == "/fault_status":
            last_status = (schema, message.data)
        if channel.topic not in wanted:
            continue
        counts[channel.topic] += 1
        try:
            if channel.topic == "/parameter_events":
                event = decode(schema, message.data)
                declared.setdefault(event.node, {}).update(parameter_declarations(event))
                if event.node == "/plant":   # the plant changes before it publishes the state it acts on
                    plant_pending.append(event)
                else:                        # the controller, on the state last recorded (log-time order)
                    events += parameter_changes(event, ns_to_seconds(max(states) if states else 0))
                continue
            if channel.topic == "/reference":
                windows.append(parse_joint_trajectory(message.data))
                continue
            msg = parse_joint_state(message.data)
        except CdrError as exc:
            raise BagError(f"{path}: a {channel.topic} message cannot be decoded: {exc}") from None
        if channel.topic in ("/joint_states", "/plant/true_joint_states"):
            while plant_pending and channel.topic == "/joint_states":
                events += parameter_changes(plant_pending.pop(0), ns_to_seconds(msg.stamp_ns))
            names = names or list(msg.name)
            values = tuple(order_by_name(msg.name, v, names) for v in (msg.position, msg.velocity, msg.effort))
            (truth if channel.topic != "/joint_states" else states)[msg.stamp_ns] = values
        else:
            sig[TOPIC_TO_SIGNAL[channel.topic]][msg.stamp_ns] = msg.position
    if not states:
        raise BagError(f"{path}: no /joint_states messages")
    for event in plant_pending:   # changed after the last state
        events += parameter_changes(event, ns_to_seconds(max(states)))
    events.sort(key=lambda e: e["t"])
    states.update(truth)   # the encoders may have lied to the controller: the metrics use the truth
    book = ReferenceBook(names, keep_ns=1 << 62)
    for window in windows:
        book.add(window)
    stamps = sorted(states)
    refs = [book.at(s) for s in stamps]
    missing = [s for s, r in zip(stamps, refs) if r is None]
    if missing:
        raise BagError(f"{path}: /reference has no sample for {len(missing)} of {len(stamps)} states "
                       f"(first at t={ns_to_seconds(missing[0]):g} s)")
    arr = lambda i: np.array([states[s][i] for s in stamps])  # noqa: E731
    q_ref = np.array([r.q for r in refs])
    signals, signal_times = {}, {}
    n = len(names)
    for key, series in sig.items():
        ts = sorted(series)
        values = np.array([series[s] for s in ts])
        signals[key] = values.reshape(len(ts), n, -1) if key == "weights" else values
        signal_times[key] = ns_to_seconds(np.array(ts))
    params = run_parameters(meta)
    for node in ("/trajectory", "/plant", "/controller"):   # the values at start, where they were recorded
        params.update(declared.get(node, {}))
    law = declared.get("/controller", {}).get("control_law") or meta.get("ftc_ros", {}).get(
        "control_law", params.get("control_law", "unknown"))
    run_values = run_status_values(decode(*last_status).status) if last_status else None
    by_node = {f"/{n}": node_parameters(meta, n) for n in ("plant", "trajectory", "controller")}
    return BagRun(str(bag), law, names, ns_to_seconds(np.array(stamps)), arr(0), arr(1), q_ref, arr(2),
                  fault_onset(params, events), signals, signal_times, meta, dict(counts), params, events,
                  recount=run_completeness(tally, run_values, by_node),
                  detections=sorted(found.values(), key=lambda d: (d["t"], d["joint"])))


#: Where the controller says what it detected (``ControllerNode.publish_detections``).
DIAGNOSTICS = "/controller/diagnostics"


def detections_in(array) -> list[dict]:
    """The detections one /controller/diagnostics message lists (``detection<i>.joint``, ``.t``, ``.source``,
    ``.residual`` of its "controller: fault detection" status): each detection is in every later message of
    the same law's detector, so a run's are the union over its messages."""
    out = []
    for status in array.status:
        if status.name != "controller: fault detection":
            continue
        values = {kv.key: kv.value for kv in status.values}
        for i in range(len(values)):
            if f"detection{i}.joint" not in values:
                break
            out.append({"joint": values[f"detection{i}.joint"], "t": float(values[f"detection{i}.t"]),
                        "source": values[f"detection{i}.source"],
                        "residual": float(values[f"detection{i}.residual"])})
    return out


def node_parameters(meta: dict, node: str) -> dict:
    """One node's parameters as the recorder stored them (``parameters/<node>``)."""
    return yaml.safe_load(meta.get("ftc_ros", {}).get(f"parameters/{node}", "") or "{}") or {}


def run_parameters(meta: dict) -> dict:
    """The nodes' parameters at the start of the run, merged (/trajectory, /plant, /controller)."""
    out: dict = {}
    for node in ("trajectory", "plant", "controller"):
        out.update(node_parameters(meta, node))
    return out


def fault_onset(params: dict, events: list[dict]) -> float | None:
    """When the fault acted: the configured onset, or the time it was switched on while running."""
    enabled, onset = bool(params.get("fault.enabled")), params.get("fault.onset")
    relative = params.get("fault.onset_mode") == "relative"
    for e in events:
        if e["node"] != "/plant":
            continue
        if e["name"] == "fault.onset":
            onset = e["t"] + float(e["value"]) if relative else e["value"]
        elif e["name"] == "fault.enabled" and e["value"] and not enabled:
            enabled = True   # switched on while running: it acts from then (or from a later onset)
            onset = e["t"] if onset is None or relative else max(e["t"], float(onset))
    return float(onset) if enabled and onset is not None else None


_DECODERS: dict[tuple[str, bytes], object] = {}


def decode(schema, data: bytes):
    """A message decoded through its own schema (``mcap_ros2``), for the types we have no CDR reader of."""
    from mcap_ros2.decoder import DecoderFactory
    key = (schema.name, bytes(schema.data))   # a schema id is per file: two bags may give one id two types
    if key not in _DECODERS:
        _DECODERS[key] = DecoderFactory().decoder_for("cdr", schema)
    return _DECODERS[key](data)


def parameter_value(v):
    """rcl_interfaces/ParameterValue -> Python (type codes of ParameterType)."""
    fields = {1: "bool_value", 2: "integer_value", 3: "double_value", 4: "string_value", 5: "byte_array_value",
              6: "bool_array_value", 7: "integer_array_value", 8: "double_array_value", 9: "string_array_value"}
    value = getattr(v, fields.get(v.type, "string_value"), None)
    return list(value) if isinstance(value, (list, tuple, bytes)) else value


def parameter_declarations(event) -> dict:
    """The parameters a node declared (their values at its start), from one ParameterEvent."""
    return {p.name: parameter_value(p.value) for p in event.new_parameters}


def parameter_changes(event, t: float) -> list[dict]:
    """The changed parameters of one ParameterEvent (declarations at start-up are not changes)."""
    return [{"t": t, "node": event.node, "name": p.name, "value": parameter_value(p.value)}
            for p in event.changed_parameters if event.node in ("/plant", "/controller", "/trajectory")]

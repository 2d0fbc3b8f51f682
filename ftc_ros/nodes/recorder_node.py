"""recorder_node: records the run's topics to an MCAP bag, as ``ros2 bag record -s mcap`` would.

Raw subscriptions, drained in batches every ``batch_period`` (the recorder does not wake for
each of the ~3,000 messages a second; the reliable queues of ``queue_depth`` hold them in
between); message log time = receive time, publish time = send time; per-channel QoS and type
hash taken from the publishers on the graph. The chunk in progress goes to disk at least every
``flush_period``, so a killed recorder loses at most that much (``ftc-ros reindex`` rebuilds the
summary); SIGINT or SIGTERM finish the file (summary, index, metadata). The run's parameters
(fetched from /plant and /controller, plus an optional ``metadata_file``) go into an MCAP
metadata record ``ftc_ros`` as soon as they are known. A write that fails (a full disk) is
reported on /rosout; the recorder keeps what it wrote and exits with code 1.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock, ClockType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import deserialize_message
from std_msgs.msg import Header

from ..arm.kinematics import TfDeriver
from ..bag.completeness import Tally, holes, run_completeness, run_status_values
from ..bag.reindex import recoverable
from ..bag.writer import BagWriter
from ..params.schema import RECORDER_DEFAULTS, RECORDER_RULES, node_params
from ..results.provenance import collect, sha256
from ..rules import check
from ..wire import jsonio, yamlio
from ..wire.cdr import header_stamp_ns, parse_joint_state
from ..wire.tfmsg import encode_tf, parse_string, tf_schema_text, tf_type_hash
from ..wire.topics import DERIVED_TOPICS, LATCHED_TOPICS, RECORDER_PROGRESS, RUN_TOPICS
from .common import PROGRESS_QOS, Inbox, declare_all, destroyed_if_refused, node_main, tf_on_graph, to_stamp

DEFAULTS = RECORDER_DEFAULTS


def recorder_docs() -> dict[str, str]:
    return node_params("recorder").docs()


#: How long the ready conditions must hold before ready_file is written: participants that were on
#: the domain before this recorder (another graph's plant) have answered discovery by then.
READY_SETTLE_S = 1.0
#: Wall seconds after which an unanswered parameter request is sent again.
PARAM_RETRY_S = 5.0
#: ``stop_when_done``: wall seconds a finished run's bag waits (instead of ``done_grace``) for a topic the
#: run must have and this recorder never heard: on a busy machine discovery of its publisher can take
#: longer than the whole run (a hand-started 0.5 s run: /reference matched after the plant was done).
UNHEARD_PATIENCE_S = 30.0


def _qos_dict(q) -> dict:
    return {"history": int(q.history.value), "depth": int(q.depth), "reliability": int(q.reliability.value),
            "durability": int(q.durability.value), "liveliness": int(q.liveliness.value)}


class RecorderNode(Node):
    """The /recorder node."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("recorder", **kwargs)   # NodeOptions: context, parameter_overrides, ...
        declare_all(self, DEFAULTS, tuple(DEFAULTS), recorder_docs())
        get = lambda n: self.get_parameter(n).value  # noqa: E731
        out = get("output") or time.strftime("bag_%Y_%m_%d-%H_%M_%S")
        self.extra = {}
        self.provenance = collect(sys.argv, program="recorder_node", params_file="", subprocesses=False)
        if get("metadata_file"):
            path = Path(get("metadata_file"))
            if not path.is_file():
                raise FileNotFoundError(f"metadata_file not found: {path}")
            self.extra = {str(k): v if isinstance(v, str) else yaml.safe_dump(v) for k, v in
                          (yamlio.read_file(path, "metadata_file") or {}).items()}
        check(RECORDER_RULES, {n: get(n) for n in DEFAULTS})   # every value against its rule, one message format
        try:
            self.bag = BagWriter(out, chunk_size=int(get("chunk_size")))
        except OSError as exc:
            raise ValueError(f"output {out}: cannot write a bag there ({exc.strerror or exc})") from None
        self.sim_time, self.sim_now = bool(get("use_sim_time")), 0
        self.wall = Clock(clock_type=ClockType.STEADY_TIME)   # timers on wall time: sim time may stand still
        graph_tf = tf_on_graph()   # with tf2_msgs, /tf and /tf_static are recorded from the graph (the plant's)
        self.tf = None if graph_tf else TfDeriver()
        self.param_nodes = list(get("parameter_nodes"))
        self.params: dict[str, dict] = {}
        self.param_requests: dict[str, float] = {}   # node -> when its parameters were last asked for
        self.param_clients: dict[str, AsyncParameterClient] = {}
        self.done, self.exit_code, self.failed = False, 0, None
        self.stop_when_done, self.done_grace = bool(get("stop_when_done")), float(get("done_grace"))
        self.run_ended: float | None = None   # wall time the plant said its run is done, or of the last state since
        self.newest_at_end = -1   # the newest state written when run_ended was set
        # The subscriptions live on a node that no executor waits on: nothing wakes per message;
        # drain() takes what the queues hold, every batch_period.
        topics = {t: RUN_TOPICS[t] for t in get("topics")} | (DERIVED_TOPICS if graph_tf else {})
        self.inbox = Inbox(self, "recorder_inbox", topics, get("queue_depth"), (*LATCHED_TOPICS, "/tf_static"))
        # The lockstep plant runs at most recorder_lead periods ahead of what this says is written.
        self.pub_progress = self.create_publisher(Header, RECORDER_PROGRESS, PROGRESS_QOS)
        self.acked_ns, self.tally, self.last_run_status = -1, Tally(), None
        self.create_timer(get("batch_period"), self.drain, clock=self.wall)
        self.create_timer(get("flush_period"), self.flush, clock=self.wall)
        self.create_timer(0.1, self.fetch_parameters, clock=self.wall)
        self.ready_file = Path(get("ready_file")) if get("ready_file") else None
        self.ready_topics = [t for t in get("ready_topics") if t]
        self.ready_since: float | None = None
        if self.ready_file:
            self.ready_timer = self.create_timer(0.05, self.check_ready, clock=self.wall)
        self.get_logger().info(f"recording {len(get('topics'))} topics to {self.bag.path}")

    def check_ready(self) -> None:
        """Write ``ready_file`` once every ``ready_topics`` topic has had a publisher in this node's graph
        (and its node in the graph's node list) for :data:`READY_SETTLE_S`; with the nodes seen then."""
        counts = {t: self.count_publishers(t) for t in self.ready_topics}
        nodes = sorted(f"{ns.rstrip('/')}/{name}" for name, ns in self.get_node_names_and_namespaces())
        publishers = {f"{i.node_namespace.rstrip('/')}/{i.node_name}" for t in self.ready_topics
                      for i in self.get_publishers_info_by_topic(t)}
        if not (all(counts.values()) and publishers <= set(nodes)):   # the node list must have caught up too
            self.ready_since = None
            return
        now = time.monotonic()
        self.ready_since = self.ready_since or now
        if now - self.ready_since >= READY_SETTLE_S:   # time for a graph already there to answer discovery
            # who else publishes states and commands: before the plant starts, a state publisher is foreign
            nodes += sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name} publishes {topic}"
                            for topic in ("/joint_states", "/clock") for i in self.get_publishers_info_by_topic(topic))
            tmp = self.ready_file.with_name(self.ready_file.name + ".tmp")   # whole or not at all
            tmp.write_text("".join(f"{t} {c}\n" for t, c in counts.items()) + "".join(f"node {n}\n" for n in nodes))
            tmp.replace(self.ready_file)
            self.destroy_timer(self.ready_timer)

    def drain(self) -> None:
        """Write every message waiting in the queues, in the order received (log time = receive time,
        or with ``use_sim_time`` the sim time then: the newest /clock or /joint_states stamp; publish
        time = send time), and the /tf and /tf_static derived from them."""
        if self.failed is not None:
            return
        batch = self.inbox.take()
        try:
            for received, topic, type_name, data, sent in batch:
                if topic in ("/clock", "/joint_states"):
                    self.sim_now = max(self.sim_now, header_stamp_ns(data))
                log_ns = self.sim_now if self.sim_time else received
                if topic not in self.bag.topics:
                    self.register(topic, type_name)
                self.bag.write(topic, data, log_ns, sent)
                if topic not in DERIVED_TOPICS:   # /tf is not the run's record, whether taken or derived
                    self.count(topic, data)
                if self.tf is not None:
                    self.derive(topic, data, log_ns, sent)
        except OSError as exc:
            self.fail(exc)
            return
        self.acknowledge()
        self.end_with_the_run()

    def end_with_the_run(self) -> None:
        """``stop_when_done``: once the plant's run is done and the bag holds every state of it (or
        ``done_grace`` wall seconds later), stop: the bag is finished as on Ctrl-C, exit code 0."""
        if not self.stop_when_done or self.run_ended is None or self.done:
            return
        report = self.run_completeness()
        newest = self.tally.newest.get("/joint_states", -1)
        if newest != self.newest_at_end:   # states still arriving: the grace counts from the last of them
            self.newest_at_end, self.run_ended = newest, time.monotonic()
        waited = time.monotonic() - self.run_ended
        # a topic the run must have and this recorder never heard (its publisher not discovered yet, a busy
        # machine): more patience, so that a latched /reference still reaches the bag
        unheard = [t for t, e in report["topics"].items() if e.get("missing") and not self.tally.messages[t]]
        patience = max(self.done_grace, UNHEARD_PATIENCE_S) if unheard else self.done_grace
        if (report["known"] and report["complete"]) or waited >= patience:
            self.get_logger().info(f"the plant's run is done: finishing the bag and exiting "
                                   f"({'complete' if report['complete'] else f'after {waited:.1f} s'}; "
                                   "stop_when_done:=false records on)")
            self.done = True

    def count(self, topic: str, data: bytes) -> None:
        """Tally what was written (:mod:`ftc_ros.bag.completeness`); keep the plant's last run status."""
        self.tally.add(topic, data)
        if topic == "/fault_status":
            self.last_run_status = data
            values = run_status_values(deserialize_message(data, DiagnosticArray).status)
            state = (values or {}).get("state")
            if state == "done" and self.run_ended is None:
                self.run_ended = time.monotonic()
            elif state in ("waiting", "running"):   # a new run of a plant started again
                self.run_ended = None

    def acknowledge(self) -> None:
        """Tell the plant the newest /joint_states written (/recorder/progress), when it moved on."""
        newest = self.tally.newest.get("/joint_states", -1)
        if newest > self.acked_ns:
            self.acked_ns = newest
            self.pub_progress.publish(Header(stamp=to_stamp(newest), frame_id="recorder"))

    def derive(self, topic: str, data: bytes, log_ns: int, sent: int) -> None:
        """/tf_static from /robot_description, /tf from each /joint_states (robot_state_publisher's)."""
        if topic == "/robot_description" and self.tf.poses is None:
            self.tf.start(parse_string(data))
            for name in DERIVED_TOPICS:   # robot_state_publisher's QoS: /tf volatile, /tf_static transient local
                qos = {"history": 1, "depth": 100 if name == "/tf" else 1, "reliability": 1,
                       "durability": 2 if name == "/tf" else 1, "liveliness": 1}
                self.bag.add_topic(name, DERIVED_TOPICS[name], [qos], tf_type_hash(),
                                   schema_data=tf_schema_text().encode())
            static_log = 0 if self.sim_time else log_ns   # at the start of the timeline
            self.bag.write("/tf_static", encode_tf(self.tf.poses.static_transforms(), 0), static_log, sent)
            for state, state_log, state_sent in self.tf.pending:   # states that came before the URDF
                self.write_tf(state, state_log, state_sent)
            self.tf.pending.clear()
        elif topic == "/joint_states":
            if self.tf.poses is None:
                if len(self.tf.pending) < 100_000:
                    self.tf.pending.append((data, log_ns, sent))
            else:
                self.write_tf(data, log_ns, sent)

    def write_tf(self, state: bytes, log_ns: int, sent: int) -> None:
        """/tf derived from a /joint_states message (the URDF's poses), written beside it."""
        tf = self.tf.encode(parse_joint_state(state))
        if tf is not None:
            self.bag.write("/tf", tf, log_ns, sent)

    def flush(self) -> None:
        """Put the chunk in progress on disk (what a killed recorder may lose is at most ``flush_period``)."""
        if self.failed is None:
            try:
                self.bag.flush()
            except OSError as exc:
                self.fail(exc)

    def fail(self, exc: OSError) -> None:
        """A write failed (full disk, I/O error): say so on /rosout, keep what is written, stop (exit 1)."""
        self.failed, self.done, self.exit_code = exc, True, 1
        total = sum(t.count for t in self.bag.topics.values())
        try:
            kept = f"{recoverable(self.bag.path)} of the {total} messages it was given are on disk"
        except OSError:
            kept = f"what is on disk of the {total} messages it was given is kept"
        self.get_logger().error(f"cannot write {self.bag.path}: {exc.strerror or exc}; stopping the recording. "
                                f"{kept} (what ftc-ros reindex recovers: run ftc-ros reindex {self.bag.dir})")

    def register(self, topic: str, type_name: str) -> None:
        infos = self.get_publishers_info_by_topic(topic)
        type_hash = str(infos[0].topic_type_hash) if infos else ""
        self.bag.add_topic(topic, type_name, [_qos_dict(i.qos_profile) for i in infos] or [{}], type_hash)

    def fetch_parameters(self) -> None:
        """Once each node of ``parameter_nodes`` is up, store all its parameters (once). A request with no
        answer after :data:`PARAM_RETRY_S` is sent again: a service's response can be lost (Fast DDS:
        "failed to send response (timeout)" while the client's reader is not yet matched)."""
        now = time.monotonic()
        for name in self.param_nodes:
            if name in self.params or now - self.param_requests.get(name, -PARAM_RETRY_S) < PARAM_RETRY_S:
                continue
            if name not in self.param_clients:   # one client per node, made once
                self.param_clients[name] = AsyncParameterClient(self, name)
            client = self.param_clients[name]
            if not client.services_are_ready():
                continue
            self.param_requests[name] = now
            client.list_parameters(callback=lambda fut, n=name, c=client: self._got_names(n, c, fut))

    def _got_names(self, name, client, fut) -> None:
        names = list(fut.result().result.names)
        client.get_parameters(names, callback=lambda f: self._got_values(name, names, f))

    def _got_values(self, name, names, fut) -> None:
        if name in self.params:   # the answer to a request sent again, after the first one's
            return
        self.params[name] = {k: parameter_value_to_python(v) for k, v in zip(names, fut.result().values)}
        if self.failed is None:   # each node's parameters as they come (a node may never come)
            try:   # into the bag at once: a killed recording keeps the run's parameters
                self.bag.add_run_metadata(self.run_metadata())
            except OSError as exc:
                self.fail(exc)
                return
            # said once they are in the file (a monitor, or a test, may kill the recorder on this line)
            self.get_logger().info(f"stored the parameters of {name} ({len(names)})")

    def run_metadata(self) -> dict[str, str]:
        """What the bag's ``ftc_ros`` record says about the run: the launcher's metadata, provenance (what
        the recorder knows, when started by hand) and the parameters of the graph's nodes."""
        meta = dict(self.extra)
        if "provenance" not in meta:   # recorded by hand: what the recorder can know of the run
            urdf = self.params.get("/plant", {}).get("robot_description_file")
            if urdf:
                self.provenance.update(urdf=urdf, urdf_sha256=sha256(urdf))
            meta["provenance"] = yaml.safe_dump(self.provenance, sort_keys=False)
        for name, values in self.params.items():
            meta[f"parameters{name}"] = yaml.safe_dump(
                {k: list(v) if not isinstance(v, (str, int, float, bool)) else v for k, v in sorted(values.items())})
        controller = self.params.get("/controller", {})
        if "control_law" in controller:
            meta.setdefault("control_law", controller["control_law"])
        return meta

    def run_completeness(self) -> dict:
        """Expected against recorded per topic, from the plant's last run status and the parameters."""
        values = None
        if self.last_run_status is not None:
            values = run_status_values(deserialize_message(self.last_run_status, DiagnosticArray).status)
        return run_completeness(self.tally, values, self.params)

    def close(self) -> None:
        """Drain, then finish the bag: completeness, summary, index, metadata (also on SIGINT/SIGTERM)."""
        self.drain()
        try:
            report = self.run_completeness()
            self.bag.custom_data["completeness"] = jsonio.dumps(report, indent=None)
            if report["known"] and not report["complete"]:
                self.get_logger().warning("the bag misses messages: " + "; ".join(holes(report)))
            self.bag.close({**self.run_metadata(), "completeness": jsonio.dumps(report, indent=None)})
        except OSError as exc:
            self.fail(exc)
            return
        finally:
            self.inbox.destroy()
        counts = {t.name: t.count for t in self.bag.topics.values()}
        self.get_logger().info(f"wrote {self.bag.path} ({sum(counts.values())} messages: {counts})")


def main(argv: list[str] | None = None) -> int:
    return node_main("recorder_node", __doc__, lambda: DEFAULTS, RecorderNode, argv, SingleThreadedExecutor,
                     recorder_docs())


if __name__ == "__main__":
    sys.exit(main())

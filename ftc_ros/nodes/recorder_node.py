"""recorder_node: records the run's topics to an MCAP bag, as ``ros2 bag record -s mcap`` would.

Raw subscriptions (no deserialization on the hot path); message log time = receive time,
publish time = send time; per-channel QoS and type hash taken from the publishers on the graph.
Chunks are small and go straight to disk (a crash loses at most the last one); SIGINT or SIGTERM
finish the file (summary, index, metadata). The run's parameters (fetched from /plant and
/controller, plus an optional ``metadata_file``) go into an MCAP metadata record ``ftc_ros``.
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

import yaml
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..bag.writer import BagWriter
from ..topics import RUN_TOPICS
from .common import declare_all, node_main

DEFAULTS = {"output": "", "topics": list(RUN_TOPICS), "metadata_file": "", "parameter_nodes": ["/plant", "/controller"],
            "chunk_size": 128 * 1024, "send_times": True}
DOCS = {"output": "bag directory (default bag_<date>_<time>)", "topics": "topics to record",
        "metadata_file": "YAML of extra run metadata to store", "parameter_nodes": "nodes whose parameters are stored",
        "send_times": "store each message's send time (SingleThreadedExecutor); false: publish time = receive "
                      "time, with rclpy's faster EventsExecutor (read-only)"}
RECORD_QOS = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
LATCHED_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)


def get_message(type_name: str):
    """``pkg/msg/Type`` -> the generated Python class."""
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def _qos_dict(q) -> dict:
    return {"history": int(q.history.value), "depth": int(q.depth), "reliability": int(q.reliability.value),
            "durability": int(q.durability.value), "liveliness": int(q.liveliness.value)}


class RecorderNode(Node):
    """The /recorder node."""

    def __init__(self):
        super().__init__("recorder")
        declare_all(self, DEFAULTS, tuple(DEFAULTS), DOCS)
        get = lambda n: self.get_parameter(n).value  # noqa: E731
        out = get("output") or time.strftime("bag_%Y_%m_%d-%H_%M_%S")
        self.extra = {}
        if get("metadata_file"):
            path = Path(get("metadata_file"))
            if not path.is_file():
                raise FileNotFoundError(f"metadata_file not found: {path}")
            self.extra = {str(k): v if isinstance(v, str) else yaml.safe_dump(v) for k, v in
                          (yaml.safe_load(path.read_text()) or {}).items()}
        self.bag = BagWriter(out, chunk_size=int(get("chunk_size")))
        self.param_nodes = list(get("parameter_nodes"))
        self.send_times = bool(get("send_times"))
        self.params: dict[str, dict] = {}
        self.param_requests: dict[str, object] = {}
        self.param_clients: dict[str, AsyncParameterClient] = {}
        self.done = False
        for topic in get("topics"):
            type_name = RUN_TOPICS.get(topic)
            if type_name is None:
                raise ValueError(f"unknown topic {topic!r}: the recorder knows {list(RUN_TOPICS)}")
            qos = LATCHED_QOS if topic == "/reference" else RECORD_QOS
            self.create_subscription(get_message(type_name), topic, self._callback(topic, type_name), qos, raw=True)
        self.create_timer(0.5, self.fetch_parameters)
        self.get_logger().info(f"recording {len(get('topics'))} topics to {self.bag.path}")

    def _callback(self, topic: str, type_name: str):
        write = self.bag.write

        def with_info(data: bytes, info: dict) -> None:
            if topic not in self.bag.topics:
                self.register(topic, type_name)
            write(topic, data, info.get("received_timestamp") or time.time_ns(),
                  info.get("source_timestamp") or time.time_ns())

        def without_info(data: bytes) -> None:  # EventsExecutor: no message info with raw messages
            if topic not in self.bag.topics:
                self.register(topic, type_name)
            now = time.time_ns()
            write(topic, data, now, now)
        return with_info if self.send_times else without_info

    def register(self, topic: str, type_name: str) -> None:
        infos = self.get_publishers_info_by_topic(topic)
        type_hash = str(infos[0].topic_type_hash) if infos else ""
        self.bag.add_topic(topic, type_name, [_qos_dict(i.qos_profile) for i in infos] or [{}], type_hash)

    def fetch_parameters(self) -> None:
        """Once each node of ``parameter_nodes`` is up, store all its parameters (once)."""
        for name in self.param_nodes:
            if name in self.params or name in self.param_requests:
                continue
            if name not in self.param_clients:   # one client per node, made once
                self.param_clients[name] = AsyncParameterClient(self, name)
            client = self.param_clients[name]
            if not client.services_are_ready():
                continue
            self.param_requests[name] = client
            client.list_parameters(callback=lambda fut, n=name, c=client: self._got_names(n, c, fut))

    def _got_names(self, name, client, fut) -> None:
        names = list(fut.result().result.names)
        client.get_parameters(names, callback=lambda f: self.params.__setitem__(
            name, {k: parameter_value_to_python(v) for k, v in zip(names, f.result().values)}))

    def run_metadata(self) -> dict[str, str]:
        meta = dict(self.extra)
        for name, values in self.params.items():
            meta[f"parameters{name}"] = yaml.safe_dump(
                {k: list(v) if not isinstance(v, (str, int, float, bool)) else v for k, v in sorted(values.items())})
        controller = self.params.get("/controller", {})
        if "control_law" in controller:
            meta.setdefault("control_law", controller["control_law"])
        return meta

    def close(self) -> None:
        self.bag.close(self.run_metadata())
        counts = {t.name: t.count for t in self.bag.topics.values()}
        print(f"[recorder] wrote {self.bag.path} ({sum(counts.values())} messages: {counts})", flush=True)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    single = "send_times:=false" not in " ".join(argv)   # message info needs SingleThreadedExecutor
    return node_main("recorder_node", __doc__, lambda: DEFAULTS, RecorderNode, argv,
                     SingleThreadedExecutor if single else None)


if __name__ == "__main__":
    sys.exit(main())

"""Write an MCAP file the way ``ros2 bag record -s mcap`` does (Jazzy), without rosbag2.

Profile ``ros2``; one ``ros2msg`` schema per type (full dependency text); one ``cdr`` channel
per topic with ``offered_qos_profiles`` and ``topic_type_hash``; message log time = receive
time, publish time = send time; a ``rosbag2`` metadata record and a ``metadata.yaml`` beside
the file. Chunks are small and written straight to the OS, so a crash loses at most the chunk
being filled; :meth:`BagWriter.close` writes the summary and index.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from ..wire.msgdefs import schema_text

INFINITE = {"sec": 9223372036, "nsec": 854775807}
DEFAULT_CHUNK_BYTES = 128 * 1024


def qos_yaml(profiles: list[dict]) -> str:
    """rosbag2's offered_qos_profiles YAML (integer enums, as Humble and Jazzy both read)."""
    items = []
    for p in profiles:
        items.append({"history": p.get("history", 1), "depth": p.get("depth", 10),
                      "reliability": p.get("reliability", 1), "durability": p.get("durability", 2),
                      "deadline": INFINITE, "lifespan": INFINITE, "liveliness": p.get("liveliness", 1),
                      "liveliness_lease_duration": INFINITE, "avoid_ros_namespace_conventions": False})
    return yaml.safe_dump(items, sort_keys=False).rstrip("\n")


class _DirectStream:
    """An unbuffered binary sink: every write reaches the OS at once (crash safety)."""

    def __init__(self, path: Path):
        self.fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        self.offset = 0

    def write(self, data) -> int:
        view = memoryview(data)
        while view:
            n = os.write(self.fd, view)
            view = view[n:]
        self.offset += len(data)
        return len(data)

    def tell(self) -> int:
        return self.offset

    def flush(self) -> None:
        pass

    def close(self) -> None:
        os.fsync(self.fd)
        os.close(self.fd)


@dataclass
class _Topic:
    channel_id: int
    name: str
    type_name: str
    qos: str
    type_hash: str
    count: int = 0
    extra: dict = field(default_factory=dict)


class BagWriter:
    """A bag directory ``<dir>/`` with ``<dir-name>_0.mcap`` and ``metadata.yaml``."""

    def __init__(self, bag_dir: str | Path, chunk_size: int = DEFAULT_CHUNK_BYTES,
                 compression: CompressionType = CompressionType.ZSTD, file_name: str | None = None):
        self.dir = Path(bag_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.path = self.dir / (file_name or f"{self.dir.name}_0.mcap")
        self.stream = _DirectStream(self.path)
        self.writer = Writer(self.stream, chunk_size=chunk_size, compression=compression)
        self.writer.start(profile="ros2", library="ftc_ros recorder (rosbag2-compatible)")
        self.schemas: dict[str, int] = {}
        self.topics: dict[str, _Topic] = {}
        self.first_ns: int | None = None
        self.last_ns = 0
        self.closed = False
        self.run_metadata_written = False
        self.custom_data: dict[str, str] = {}   # rosbag2's custom_data (string -> string) in metadata.yaml
        self.last_run_metadata: dict[str, str] | None = None

    def add_topic(self, name: str, type_name: str, qos_profiles: list[dict] | str, type_hash: str = "",
                  schema_data: bytes | None = None) -> int:
        """A channel for ``name``; ``qos_profiles`` as dicts, or already as rosbag2's YAML text."""
        if name in self.topics:
            return self.topics[name].channel_id
        if type_name not in self.schemas:
            self.schemas[type_name] = self.writer.register_schema(
                name=type_name, encoding="ros2msg", data=schema_data or schema_text(type_name).encode())
        qos = qos_profiles if isinstance(qos_profiles, str) else qos_yaml(qos_profiles)
        cid = self.writer.register_channel(topic=name, message_encoding="cdr", schema_id=self.schemas[type_name],
                                           metadata={"offered_qos_profiles": qos, "topic_type_hash": type_hash})
        self.topics[name] = _Topic(cid, name, type_name, qos, type_hash)
        return cid

    def write(self, topic: str, data: bytes, log_ns: int, publish_ns: int) -> None:
        """One serialized message at ``log_ns`` (receive time) on ``topic``; the chunk is flushed to disk every
        ``flush_period``."""
        t = self.topics[topic]
        t.count += 1
        self.writer.add_message(t.channel_id, log_time=log_ns, data=data, publish_time=publish_ns, sequence=t.count)
        if self.first_ns is None or log_ns < self.first_ns:
            self.first_ns = log_ns
        self.last_ns = max(self.last_ns, log_ns)

    def flush(self) -> None:
        """End the chunk in progress and hand it to the OS: a killed recorder loses only what came
        after the last flush (``ftc-ros reindex`` rebuilds the summary of what is on disk)."""
        self.writer.flush()

    def add_run_metadata(self, run_metadata: dict[str, str]) -> None:
        """The run's ``ftc_ros`` metadata record, written at once (a killed recording keeps it). Written
        again when it grows (a node's parameters arrive later): readers take the last record of a name."""
        record = {k: str(v) for k, v in run_metadata.items()}
        if record == self.last_run_metadata:
            return
        self.writer.add_metadata("ftc_ros", record)
        self.last_run_metadata = record
        self.run_metadata_written = True

    def bag_metadata(self) -> dict:
        """rosbag2's metadata (``metadata.yaml``'s ``rosbag2_bagfile_information``) of what was written."""
        start = self.first_ns or 0
        total = sum(t.count for t in self.topics.values())
        return {"rosbag2_bagfile_information": {
            "version": 8, "storage_identifier": "mcap", "ros_distro": "jazzy",
            "duration": {"nanoseconds": self.last_ns - start},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": total,
            "topics_with_message_count": [
                {"topic_metadata": {"name": t.name, "type": t.type_name, "serialization_format": "cdr",
                                    "offered_qos_profiles": t.qos, "type_description_hash": t.type_hash},
                 "message_count": t.count} for t in self.topics.values()],
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.path.name],
            "files": [{"path": self.path.name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": self.last_ns - start}, "message_count": total}],
            "custom_data": dict(self.custom_data),
        }}

    def close(self, run_metadata: dict[str, str] | None = None) -> None:
        """Write metadata, summary and index; then ``metadata.yaml``. Safe to call twice."""
        if self.closed:
            return
        self.closed = True
        info = self.bag_metadata()
        if run_metadata:
            self.add_run_metadata(run_metadata)   # nothing new is written when it is what was written
        self.writer.add_metadata("rosbag2", {"serialized_metadata": yaml.safe_dump(info, sort_keys=False)})
        self.writer.finish()
        self.stream.close()
        self.write_metadata_yaml(info)

    def write_metadata_yaml(self, info: dict | None = None) -> None:
        """``metadata.yaml`` beside the MCAP file, as ``ros2 bag record`` writes it (completeness in
        ``custom_data``)."""
        (self.dir / "metadata.yaml").write_text(yaml.safe_dump(info or self.bag_metadata(), sort_keys=False))

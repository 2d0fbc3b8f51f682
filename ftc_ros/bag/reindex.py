"""``ftc-ros reindex BAG_DIR``: make a killed recording whole again (what ``ros2 bag reindex`` does).

A recorder killed with SIGKILL, or stopped by a full disk, leaves an MCAP file without its
summary, index and footer (and no ``metadata.yaml``): indexed readers (``mcap``'s seeking
reader, rosbags, Foxglove) refuse it. The records up to the last complete chunk are intact: this
reads them with a stream reader, stops at the first incomplete record, and writes them to a new
file with summary and index, then ``metadata.yaml``. The original is replaced only once the new
file is complete.
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from ..wire.timebase import ns_to_seconds
from .reader import MCAP_MAGIC, mcap_path
from .writer import BagWriter


@dataclass
class ReindexResult:
    """What ``reindex`` rebuilt: the file, its messages in all and per topic, and the last log time."""
    path: Path
    messages: int
    topics: dict[str, int]
    end_ns: int | None
    stopped_at: str


def _records(path: Path):
    """The file's records in order; stops quietly at the first incomplete one."""
    with open(path, "rb") as f:
        reader = StreamReader(f, skip_magic=False, validate_crcs=True)
        try:
            yield from reader.records
        except (McapError, EOFError, struct.error, ValueError) as exc:   # the truncated tail
            yield exc


def reindex(bag_dir: str | Path) -> ReindexResult:
    """Rewrite the bag's MCAP file with summary and index, and write its ``metadata.yaml``."""
    path = mcap_path(bag_dir)
    with open(path, "rb") as f:
        if f.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            raise ValueError(f"{path}: not an MCAP file (it does not start with the MCAP magic bytes)")
    work = path.with_name(path.name + ".reindexing")
    os.replace(path, work)
    try:
        result = _rewrite(work, Path(bag_dir) if Path(bag_dir).is_dir() else path.parent, path)
    except BaseException:
        os.replace(work, path)   # nothing lost: the original goes back
        raise
    work.unlink()
    return result


def _contents(source: Path):
    """What a reindex keeps, in order: ``("message", schema, channel, record)`` for each message of a
    known channel, ``("metadata", record)``, and last ``("end", why the scan stopped)``."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    for record in _records(source):
        if isinstance(record, Exception):
            yield "end", f"incomplete record at the end ({type(record).__name__}): dropped"
            return
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel) and record.schema_id in schemas:
            channels[record.id] = record
        elif isinstance(record, Message) and record.channel_id in channels:
            channel = channels[record.channel_id]
            yield "message", schemas[channel.schema_id], channel, record
        elif isinstance(record, Metadata) and record.name != "rosbag2":
            yield "metadata", record
    yield "end", "end of file"


def recoverable(path: str | Path) -> int:
    """How many messages :func:`reindex` would recover from the file as it is now (a failed recorder
    says this number, not what it had handed to the writer)."""
    return sum(1 for item in _contents(Path(path)) if item[0] == "message")


def _rewrite(source: Path, bag_dir: Path, target: Path) -> ReindexResult:
    writer = BagWriter(bag_dir, file_name=target.name)
    stopped = "end of file"
    for item in _contents(source):
        if item[0] == "end":
            stopped = item[1]
        elif item[0] == "message":
            _, schema, ch, record = item
            if ch.topic not in writer.topics:
                writer.add_topic(ch.topic, schema.name, ch.metadata.get("offered_qos_profiles", ""),
                                 ch.metadata.get("topic_type_hash", ""), schema.data)
            writer.write(ch.topic, record.data, record.log_time, record.publish_time)
        else:
            record = item[1]
            writer.writer.add_metadata(record.name, dict(record.metadata))
            writer.run_metadata_written |= record.name == "ftc_ros"
    writer.close()
    counts = {t.name: t.count for t in writer.topics.values()}
    return ReindexResult(writer.path, sum(counts.values()), counts, writer.last_ns if counts else None, stopped)


def cmd_reindex(args) -> int:
    """``ftc-ros reindex BAG``: a killed recording made whole (``ros2 bag reindex``)."""
    result = reindex(args.bag)
    span = f", up to log time {ns_to_seconds(result.end_ns):.3f} s" if result.end_ns else ""
    print(f"reindexed {result.path}: {result.messages} messages on {len(result.topics)} topics{span}; "
          f"{result.stopped_at}; metadata.yaml written")
    return 0


def register(sub) -> None:
    p = sub.add_parser("reindex", help="rebuild summary, index and metadata.yaml of a killed recording",
                       description="Rebuild the summary, index and metadata.yaml of a recording that was killed "
                                   "or hit a full disk, from what is on disk (as ros2 bag reindex does).")
    p.add_argument("bag", metavar="BAG_DIR", help="bag directory (or its .mcap file)")
    p.set_defaults(func=cmd_reindex)

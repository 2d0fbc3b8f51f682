"""``ftc-ros play BAG [--rate R] [--topics ...] [--loop]``: replay a bag onto the graph.

Like ``ros2 bag play --clock``: every message is republished as recorded (serialized bytes, no
decoding) on a publisher of its type, spaced by its original log-time gaps divided by the rate;
``/clock`` comes from the bag (the plant's sim time), so nodes with ``use_sim_time`` follow the
replay. Ctrl-C (SIGINT) or SIGTERM stops it between two messages: a handler sets a flag that the
loop and its waits look at (a KeyboardInterrupt can be lost inside a destructor or a middleware
callback; a flag cannot), the report is written and what was sent is delivered. The flag is a plain
attribute (:mod:`ftc_ros.run.signals`), not a ``threading.Event``, whose ``set`` in a handler can deadlock.
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

import yaml
from mcap.reader import make_reader

from ..bag.reader import check_bag, mcap_path
from ..run.signals import StopFlag, restore_signals, stop_on_signals
from ..wire.timebase import ns_to_seconds
from .argtypes import integer, real


def _msg_class(type_name: str):
    """``pkg/msg/Type`` -> its Python class (ImportError when the package is not installed)."""
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def _qos_for(topic: str):
    """Reliable and keep-all: a replay drops nothing for a subscriber that falls behind."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    durability = DurabilityPolicy.TRANSIENT_LOCAL if topic == "/reference" else DurabilityPolicy.VOLATILE
    return QoSProfile(depth=1, history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                      durability=durability)


def play(bag: str, rate: float = 1.0, topics: list[str] | None = None, loop: bool = False,
         progress: bool = True, wait_for_subscribers: int = 0, report: str | None = None) -> int:
    """Replay; returns the number of messages published. ``report``: a YAML file for the figures
    (messages sent, wall seconds from the first to the last publication)."""
    import rclpy
    from rclpy.duration import Duration
    from rclpy.signals import SignalHandlerOptions
    if not rate > 0:
        raise ValueError(f"--rate must be > 0, got {rate}")
    path = mcap_path(bag)
    summary = check_bag(path)   # a bad or unfinished file: one line saying what is wrong
    stop, previous = stop_on_signals()   # from another thread than the main one, the caller keeps its handlers
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)   # the signals are this function's (above)
    node = rclpy.create_node("ftc_ros_player")
    pubs: dict[int, object] = {}
    sent = 0
    try:
        channels = {cid: ch for cid, ch in summary.channels.items() if not topics or ch.topic in topics}
        for cid, ch in channels.items():
            type_name = summary.schemas[ch.schema_id].name
            try:
                msg_class = _msg_class(type_name)
            except (ImportError, AttributeError, ValueError):
                print(f"skipping {ch.topic} ({type_name}): that message type is not installed here, and rclpy "
                      "cannot publish a type without its type support", file=sys.stderr)
                continue
            pubs[cid] = node.create_publisher(msg_class, ch.topic, _qos_for(ch.topic))
        if not pubs:
            raise ValueError(f"{bag}: no topic to replay (none selected, or none of an installed type)")
        stop.wait(1.0)  # let subscribers discover the publishers
        deadline = time.monotonic() + 30.0
        while wait_for_subscribers and time.monotonic() < deadline and not stop.stopped and \
                min(p.get_subscription_count() for p in pubs.values()) < wait_for_subscribers:
            stop.wait(0.05)
        started = time.monotonic()
        while not stop.stopped:
            sent += _play_once(path, pubs, rate, progress, stop)
            if not loop:
                break
        if report:
            Path(report).write_text(yaml.safe_dump({"sent": sent, "wall_s": time.monotonic() - started,
                                                    "rate": rate, "interrupted": stop.stopped}))
        for pub in pubs.values():  # reliable delivery of the last messages before the node goes
            pub.wait_for_all_acked(Duration(seconds=1 if stop.stopped else 5))
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
        restore_signals(previous)
    return sent


#: Wall seconds a replay waits for subscribers that take nothing before it gives up.
STALL_S = 30.0


def _publish(pub, data: bytes, stop: StopFlag, topic: str) -> bool:
    """Publish ``data``; where a reliable keep-all subscriber is behind and the middleware refuses the write
    (Fast DDS: "cannot publish data", after its blocking time), wait and write it again: the replay slows
    down to the slowest subscriber and drops nothing. False once ``stop`` is set; an error after
    :data:`STALL_S` seconds of refusals."""
    from rclpy._rclpy_pybind11 import RCLError
    deadline = None
    while not stop.stopped:
        try:
            pub.publish(data)
            return True
        except RCLError as exc:
            if "cannot publish" not in str(exc):
                raise
            deadline = deadline or time.monotonic() + STALL_S
            if time.monotonic() > deadline:
                raise OSError(f"{topic}: the subscribers took no message for {STALL_S:g} s; replay stopped") from None
            stop.wait(0.01)
    return False


def _play_once(path, pubs, rate, progress, stop: StopFlag) -> int:
    """One pass over the bag at ``rate``; returns the messages published (fewer once ``stop`` is set)."""
    sent, t0_bag, t0_wall = 0, None, time.monotonic()
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=True):
            pub = pubs.get(channel.id)
            if pub is None:
                continue
            if t0_bag is None:
                t0_bag = message.log_time
            due = t0_wall + ns_to_seconds(message.log_time - t0_bag) / rate
            if (delay := due - time.monotonic()) > 0:
                stop.wait(delay)
            if stop.stopped:
                break
            if not _publish(pub, message.data, stop, channel.topic):
                break
            sent += 1
            if progress and sent % 5000 == 0:
                print(f"\r  played {sent} messages, {ns_to_seconds(message.log_time - t0_bag):.1f} s of the bag",
                      end="", file=sys.stderr, flush=True)
    if progress:
        print(f"\r  played {sent} messages{' ' * 30}", file=sys.stderr)
    return sent


def cmd_play(args) -> int:
    """``ftc-ros play BAG``: republish a bag with its timing (``ros2 bag play``); a type not installed is skipped
    and said."""
    play(args.bag, args.rate, args.topics, args.loop, wait_for_subscribers=args.wait_for_subscribers,
         report=args.report)
    return 0


def register(sub) -> None:
    p = sub.add_parser("play", help="replay a bag with its original timing and /clock",
                       description="Publish a bag's messages onto the graph with their recorded timing (scaled "
                                   "by --rate) and /clock, as ros2 bag play does.")
    p.add_argument("bag", help="bag directory or .mcap file")
    p.add_argument("--rate", type=real(hi=1e6), default=1.0, help="speed factor (default 1)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    p.add_argument("--loop", action="store_true", help="replay until interrupted")
    p.add_argument("--wait-for-subscribers", type=integer(0), default=0, metavar="N",
                   help="start only when every replayed topic has N subscribers (up to 30 s)")
    p.add_argument("--report", metavar="FILE", help="write messages sent and wall time (YAML) to FILE")
    p.set_defaults(func=cmd_play)

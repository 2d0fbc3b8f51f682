"""``python -m ftc_ros.cli.probe SECONDS OUT``: who is on this ROS_DOMAIN_ID, seen for SECONDS.

A participant that was on the domain before this one is discovered only at its next periodic
announcement (up to about 3 s with Fast DDS here), so a short look misses it. The graph runner
starts this probe beside the first nodes of a run and reads OUT (JSON: the nodes, and the
publishers of the plant's topics) before it starts the plant.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

WATCHED = ("/joint_states", "/clock", "/joint_commands")


def probe(seconds: float) -> dict:
    """The node names and the publishers of :data:`WATCHED` seen within ``seconds``."""
    import rclpy
    rclpy.init()
    node = rclpy.create_node("ftc_ros_probe")
    nodes: set[str] = set()
    publishers: dict[str, dict[str, str]] = {t: {} for t in WATCHED}   # topic -> endpoint gid -> node
    end = time.monotonic() + seconds
    try:
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.1)
            nodes |= {f"{ns.rstrip('/')}/{name}" for name, ns in node.get_node_names_and_namespaces()}
            for topic in WATCHED:   # one entry per endpoint; its node's name may arrive after it
                for i in node.get_publishers_info_by_topic(topic):
                    name = f"{i.node_namespace.rstrip('/')}/{i.node_name}"
                    if "_NODE_NAME_UNKNOWN_" not in name or str(i.endpoint_gid) not in publishers[topic]:
                        publishers[topic][str(i.endpoint_gid)] = name
    finally:
        node.destroy_node()
        rclpy.shutdown()
    nodes.discard("/ftc_ros_probe")
    return {"nodes": sorted(nodes), "publishers": {t: sorted(p.values()) for t, p in publishers.items()}}


def main(argv: list[str]) -> int:
    seconds, out = float(argv[1]), Path(argv[2])
    result = probe(seconds)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(json.dumps(result))
    tmp.replace(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

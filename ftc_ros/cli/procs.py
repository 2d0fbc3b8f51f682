"""Start and stop node processes as ``ros2 run`` would (for the experiment, benchmarks and tests)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

NODE_MODULES = {
    "plant_node": "ftc_ros.nodes.plant_node",
    "controller_node": "ftc_ros.nodes.controller_node",
    "trajectory_node": "ftc_ros.nodes.trajectory_node",
    "recorder_node": "ftc_ros.nodes.recorder_node",
    "foxglove_node": "ftc_ros.nodes.foxglove_node",
    "link_node": "ftc_ros.nodes.link_node",
}


def graph_env(domain_id: int, extra: dict[str, str] | None = None) -> dict[str, str]:
    """Environment of an isolated graph: its own ROS_DOMAIN_ID, discovery on this host only."""
    env = dict(os.environ)
    env.update({"ROS_DOMAIN_ID": str(domain_id), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
                "PYTHONUNBUFFERED": "1"})
    env.update(extra or {})
    return env


def start_node(name: str, args: list[str], env: dict[str, str], log: Path | None = None) -> subprocess.Popen:
    """``ros2 run ftc_ros <name> --ros-args ...`` (run as ``python -m``; same code, same pid after re-exec)."""
    cmd = [sys.executable, "-m", NODE_MODULES[name], "--ros-args", *args]
    if log is None:
        return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                start_new_session=True)
    with open(log, "w") as out:   # the child keeps its own copy of the descriptor
        return subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)


def stop(procs: list[subprocess.Popen], timeout: float = 5.0) -> None:
    """SIGINT each (a clean rclpy shutdown), then SIGKILL what is left after ``timeout``."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    deadline = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()

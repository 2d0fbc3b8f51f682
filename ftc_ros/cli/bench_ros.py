"""ROS benchmarks: bare rclpy round trip vs the three-process lockstep loop, and realtime latency.

Measured side by side in one run; printed as markdown (docs/performance.md).
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .procs import graph_env, start_node, stop

RATE_RE = re.compile(r"\(([0-9.]+) steps/s\)")


def echo_rate(domain: int, count: int = 3000, extra_env: dict | None = None) -> float:
    env = graph_env(domain, extra_env)
    server = subprocess.Popen([sys.executable, "-m", "ftc_ros.nodes.echo", "server"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        out = subprocess.run([sys.executable, "-m", "ftc_ros.nodes.echo", "client", str(count)], env=env,
                             capture_output=True, text=True, timeout=120, check=True)
        return float(out.stdout.strip().splitlines()[-1])
    finally:
        stop([server])


def lockstep_rate(domain: int, law: str = "nn_stsmc", duration: float = 4.0, extra_env: dict | None = None,
                  extra_args: list[str] | None = None, sim_time: bool = True) -> float:
    """Steps/s of plant + trajectory + controller in lockstep, from the plant's own count."""
    env = graph_env(domain, extra_env)
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "plant.log"
        st = f"use_sim_time:={str(sim_time).lower()}"
        others = [start_node("trajectory_node", ["-p", st], env),
                  start_node("controller_node", ["-p", st, "-p", f"control_law:={law}", *(extra_args or [])], env)]
        plant = start_node("plant_node", ["-p", f"duration:={duration}"], env, log)
        try:
            plant.wait(timeout=120 + 20 * duration)
        finally:
            stop([plant, *others])
        match = RATE_RE.search(log.read_text())
        if not match:
            raise RuntimeError(f"plant did not report a rate:\n{log.read_text()}")
        return float(match.group(1))


def run_ros_bench(domain: int = 90, duration: float = 4.0) -> str:
    rows = ["| measurement | rate [1/s] | ratio to round trip |", "| --- | --- | --- |"]
    rt = echo_rate(domain)
    rows.append(f"| bare rclpy round trip (JointState ping-pong, 2 processes) | {rt:,.0f} | 1.00 |")
    for law in ("ftsmc", "nn_stsmc"):
        r = lockstep_rate(domain + 1, law, duration)
        rows.append(f"| lockstep loop, `{law}` (plant + trajectory + controller) | {r:,.0f} | {r / rt:.2f} |")
    rt2 = echo_rate(domain + 2)
    rows.append(f"| bare rclpy round trip again (drift check) | {rt2:,.0f} | {rt2 / rt:.2f} |")
    return "\n".join(rows)


if __name__ == "__main__":
    t0 = time.time()
    print(run_ros_bench())
    print(f"\n({time.time() - t0:.0f} s)")

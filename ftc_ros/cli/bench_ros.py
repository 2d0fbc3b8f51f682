"""ROS benchmarks, measured side by side in one run (docs/performance.md).

- bare rclpy round trip between two processes (the DDS baseline);
- lockstep steps/s of the three-process loop (plant + trajectory + controller), also with the
  plant's physics made light (1 ms RK4 step) to isolate what the nodes add, and with a recorder;
- realtime mode at 1 kHz: command latency p50/p99 and deadline misses.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from .experiment import read_summary
from .procs import graph_env, start_node, stop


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


def run_loop(domain: int, law: str = "nn_stsmc", duration: float = 4.0, plant_args: list[str] = (),
             record: bool = False, extra_env: dict | None = None, recorder_args: list[str] = (),
             keep: Path | None = None) -> dict:
    """One run of the graph; returns the plant's run summary (its ``summary_file``, data, not log
    text), plus ``recorded`` (the bag's metadata.yaml message count) with ``record``."""
    env = graph_env(domain, extra_env)
    with tempfile.TemporaryDirectory() as tmp:
        out = keep or Path(tmp)
        summary_file, bag = out / "plant_summary.json", out / "bag"
        others = [start_node("trajectory_node", ["-p", "use_sim_time:=true"], env, out / "trajectory.log"),
                  start_node("controller_node", ["-p", "use_sim_time:=true", "-p", f"control_law:={law}"], env,
                             out / "controller.log")]
        recorder = None
        if record:
            recorder = start_node("recorder_node", ["-p", f"output:={bag}", *recorder_args], env, out / "rec.log")
        subs = 2 if record else 1
        plant = start_node("plant_node", ["-p", f"duration:={duration}", "-p", f"wait_for_subscribers:={subs}",
                                          "-p", f"summary_file:={summary_file}", *plant_args], env, out / "plant.log")
        try:
            plant.wait(timeout=120 + 20 * duration)
        finally:
            stop([plant, *others])
            if recorder:
                stop([recorder], timeout=30)
        summary = read_summary(summary_file)
        if not summary or summary.get("state") != "done":
            raise RuntimeError(f"the plant did not finish its run:\n{(out / 'plant.log').read_text()[-2000:]}")
        if record:
            info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
            summary["recorded"] = info["message_count"]
            summary["bag"] = str(bag)
        return summary


def run_ros_bench(domain: int = 60, duration: float = 5.0, realtime_s: float = 60.0) -> str:
    rows = ["| measurement | steps (round trips) / s | ratio to round trip |", "| --- | --- | --- |"]
    rt = echo_rate(domain)
    rows.append(f"| bare rclpy round trip (JointState ping-pong, 2 processes) | {rt:,.0f} | 1.00 |")
    light = ["-p", "integration_step:=0.001"]
    for i, (label, law, args) in enumerate([("lockstep, `ftsmc`", "ftsmc", []),
                                            ("lockstep, `nn_stsmc`", "nn_stsmc", []),
                                            ("lockstep, `nn_stsmc`, light physics (1 RK4 step per period)",
                                             "nn_stsmc", light)]):
        r = run_loop(domain + 1 + i, law, duration, args)
        rows.append(f"| {label} | {r['steps_per_s']:,.0f} | {r['steps_per_s'] / rt:.2f} |")
    rt2 = echo_rate(domain + 9)
    rows.append(f"| bare rclpy round trip again (drift check) | {rt2:,.0f} | {rt2 / rt:.2f} |")
    rows += ["", "| recorder (`nn_stsmc` lockstep), pairs run back to back | without [steps/s] | with [steps/s] | "
             "slowdown | recorded msg/s |", "| --- | --- | --- | --- | --- |"]
    slowdowns = []
    for i, label in enumerate(["pair 1", "pair 2", "pair 3"]):
        base = run_loop(domain + 20 + 2 * i, "nn_stsmc", duration)
        rec = run_loop(domain + 21 + 2 * i, "nn_stsmc", duration, record=True)
        slowdowns.append((label, 1 - rec["rate"] / base["rate"]))
        rows.append(f"| {label} | {base['steps_per_s']:,.0f} | {rec['steps_per_s']:,.0f} | {slowdowns[-1][1]:.1%} | "
                    f"{rec['recorded'] / rec['wall_s']:,.0f} |")
    if realtime_s > 0:
        r = run_loop(domain + 10, "nn_stsmc", realtime_s, ["-p", "mode:=realtime"], record=True)
        rows += ["", f"Realtime at 1 kHz for {realtime_s:g} s (`nn_stsmc`, recorder on): {r['steps']} steps in "
                 f"{r['wall_s']:.1f} s; {r['published_states']} states published; command latency "
                 f"p50 {r.get('latency_p50_ms') or float('nan'):.3f} ms, "
                 f"p99 {r.get('latency_p99_ms') or float('nan'):.3f} ms, "
                 f"max {r.get('latency_max_ms') or float('nan'):.3f} ms; deadline misses {r['deadline_misses']} "
                 f"({100 * (r.get('late_fraction') or 0):.2f} % of periods)."]
    return "\n".join(rows)


if __name__ == "__main__":
    t0 = time.time()
    print(run_ros_bench(realtime_s=float(sys.argv[1]) if len(sys.argv) > 1 else 60.0))
    print(f"\n({time.time() - t0:.0f} s)")

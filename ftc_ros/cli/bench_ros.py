"""ROS benchmarks, measured side by side in one run (docs/performance.md).

- bare rclpy round trip between two processes (the DDS baseline);
- lockstep steps/s of the three-process loop (plant + trajectory + controller), also with the
  plant's physics made light (1 ms RK4 step) to isolate what the nodes add, and with a recorder;
- realtime mode at 1 kHz: command latency p50/p99 and deadline misses.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .procs import graph_env, start_node, stop

RATE_RE = re.compile(r"after (\d+) steps in ([0-9.]+) s wall \(([0-9.]+) steps/s\)")
RT_RE = re.compile(r"deadline misses (\d+) \(([0-9.]+)%\); command latency p50 ([0-9.]+) ms p99 ([0-9.]+) ms "
                   r"max ([0-9.]+) ms")
REC_RE = re.compile(r"wrote .* \((\d+) messages")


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
             record: bool = False, extra_env: dict | None = None, recorder_args: list[str] = ()) -> dict:
    """One run of the graph; returns what the plant (and recorder) logged."""
    env = graph_env(domain, extra_env)
    with tempfile.TemporaryDirectory() as tmp:
        log, rec_log = Path(tmp) / "plant.log", Path(tmp) / "rec.log"
        others = [start_node("trajectory_node", ["-p", "use_sim_time:=true"], env),
                  start_node("controller_node", ["-p", "use_sim_time:=true", "-p", f"control_law:={law}"], env)]
        recorder = None
        if record:
            recorder = start_node("recorder_node", ["-p", f"output:={tmp}/bag", *recorder_args], env, rec_log)
        subs = 2 if record else 1
        plant = start_node("plant_node", ["-p", f"duration:={duration}", "-p", f"wait_for_subscribers:={subs}",
                                          *plant_args], env, log)
        try:
            plant.wait(timeout=120 + 20 * duration)
        finally:
            stop([plant, *others])
            if recorder:
                stop([recorder], timeout=30)
        text = log.read_text()
        m = RATE_RE.search(text)
        if not m:
            raise RuntimeError(f"plant did not report a rate:\n{text[-2000:]}")
        out = {"steps": int(m.group(1)), "wall": float(m.group(2)), "rate": float(m.group(3))}
        rt = RT_RE.search(text)
        if rt:
            out.update(misses=int(rt.group(1)), miss_pct=float(rt.group(2)), p50=float(rt.group(3)),
                       p99=float(rt.group(4)), max=float(rt.group(5)))
        if record:
            rm = REC_RE.search(rec_log.read_text())
            out["recorded"] = int(rm.group(1)) if rm else 0
        return out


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
        rows.append(f"| {label} | {r['rate']:,.0f} | {r['rate'] / rt:.2f} |")
    rt2 = echo_rate(domain + 9)
    rows.append(f"| bare rclpy round trip again (drift check) | {rt2:,.0f} | {rt2 / rt:.2f} |")
    rows += ["", "| recorder (`nn_stsmc` lockstep), pairs run back to back | without [steps/s] | with [steps/s] | "
             "slowdown | recorded msg/s |", "| --- | --- | --- | --- | --- |"]
    slowdowns = []
    variants = [("send times (default)", []), ("send_times:=false", ["-p", "send_times:=false"])] * 2
    for i, (label, rec_args) in enumerate(variants):
        base = run_loop(domain + 20 + 2 * i, "nn_stsmc", duration)
        rec = run_loop(domain + 21 + 2 * i, "nn_stsmc", duration, record=True, recorder_args=rec_args)
        slowdowns.append((label, 1 - rec["rate"] / base["rate"]))
        rows.append(f"| {label} | {base['rate']:,.0f} | {rec['rate']:,.0f} | {slowdowns[-1][1]:.1%} | "
                    f"{rec['recorded'] / rec['wall']:,.0f} |")
    if realtime_s > 0:
        r = run_loop(domain + 10, "nn_stsmc", realtime_s, ["-p", "mode:=realtime"])
        rows += ["", f"Realtime at 1 kHz for {realtime_s:g} s (`nn_stsmc`): {r['steps']} steps in {r['wall']:.1f} s; "
                 f"command latency p50 {r.get('p50', float('nan')):.3f} ms, p99 {r.get('p99', float('nan')):.3f} ms, "
                 f"max {r.get('max', float('nan')):.3f} ms; deadline misses {r.get('misses', 0)} "
                 f"({r.get('miss_pct', 0):.2f} % of periods)."]
    return "\n".join(rows)


if __name__ == "__main__":
    t0 = time.time()
    print(run_ros_bench(realtime_s=float(sys.argv[1]) if len(sys.argv) > 1 else 60.0))
    print(f"\n({time.time() - t0:.0f} s)")

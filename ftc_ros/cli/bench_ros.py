"""ROS benchmarks, measured side by side in one run (docs/performance.md).

- the machine itself: how often a busy thread is not scheduled (a virtual machine's host takes
  its CPUs away), which bounds any 1 kHz loop here;
- the bare rclpy round trip between two processes (the DDS baseline; beside it the nodes' own way,
  EventsExecutor and CDR bytes) and the lockstep loop's steps/s with the recorder in its gate against
  it, in rounds (median and range); where a lockstep step goes (``FTC_ROS_TIMELINE``); the
  recorder's cost in alternating pairs;
- realtime at 1 kHz with the recorder on: periods on time, states published, commands answering
  before the next period, latency; and every law's Table 2 MSE from its realtime bag against the
  lockstep numbers (``simulate``, bit-identical to lockstep);
- the recorder under a flood, and ``ftc-ros play --rate 4`` of a paper bag;
- CPU per process in each run ("where the time goes").

Every figure comes from data (the plant's ``summary_file``, the bag's ``metadata.yaml``), never
from log text.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from ..bag.reader import mcap_path, read_run
from ..laws import PAPER_LAWS
from ..run.machine import MachineCeiling, machine_availability
from ..run.scenario import Scenario
from ..run.simulator import simulate
from ..run.timeline import ENV, critical_path, load, ratio_budget, step_breakdown
from ..wire.live_client import LiveClient
from ..wire.timebase import ns_to_seconds
from .graph import DomainLease, GraphRunner, graph_env, requested_domain, start_node, stop

TICKS = os.sysconf("SC_CLK_TCK")


def echo_rate(domain: int, count: int = 3000, extra_env: dict | None = None, raw: bool = False) -> float:
    """Round trips/s of the bare echo (``ftc_ros.nodes.echo``; ``raw``: the nodes' own way)."""
    env = graph_env(domain, extra_env)
    path = ["raw"] if raw else []
    server = subprocess.Popen([sys.executable, "-m", "ftc_ros.nodes.echo", "server", *path], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        out = subprocess.run([sys.executable, "-m", "ftc_ros.nodes.echo", "client", str(count), *path], env=env,
                             capture_output=True, text=True, timeout=120, check=True)
        return float(out.stdout.strip().splitlines()[-1])
    finally:
        stop([server])


def publish_cost_rows(domain: int, readers: tuple[int, ...] = (0, 1, 2), count: int = 2000) -> list[str]:
    """What one ``publish`` of a raw JointState costs the publishing thread with 0, 1 and 2 readers in
    other processes, a call per ms, the thread sleeping or busy in between (``ftc_ros.nodes.echo
    publish-cost``): a lockstep step has two such calls on its critical path, each after a wait."""
    env = graph_env(domain)
    rows = ["", "| one `publish` of a JointState (raw CDR), a call per ms | readers | CPU [us], sleeping between | "
            "wall [us], sleeping between | CPU [us], busy between | wall [us], busy between |",
            "| --- | --- | --- | --- | --- | --- |"]
    for readers_now in readers:
        sinks = [subprocess.Popen([sys.executable, "-m", "ftc_ros.nodes.echo", "sink"], env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
                 for _ in range(readers_now)]
        try:
            cells = []
            for pacing in ("sleep", "busy"):
                out = subprocess.run([sys.executable, "-m", "ftc_ros.nodes.echo", "publish-cost", str(readers_now),
                                      pacing, str(count)],
                                     env=env, capture_output=True, text=True, timeout=120, check=True)
                cpu, wall = (float(v) for v in out.stdout.split()[-2:])
                cells.append((cpu, wall))
        finally:
            stop(sinks)
        (cs, ws), (cb, wb) = cells
        rows.append(f"| | {readers_now} | {cs:.1f} | {ws:.1f} | {cb:.1f} | {wb:.1f} |")
    return rows


def free_port() -> int:
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a live process (0 when it is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / TICKS


def rss_bytes(pid: int) -> int:
    """Resident memory of a live process (0 when it is gone)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def run_loop(domain: int, out: Path, law: str = "nn_stsmc", duration: float = 4.0, plant_args: list[str] = (),
             record: bool = False, extra_env: dict | None = None, recorder_args: list[str] = (),
             controller_args: list[str] = (), live: bool = False, pin: bool = False,
             rss: list | None = None) -> dict:
    """One run of the graph on ``domain`` (held by the caller), its logs (and bag) in ``out``; returns the
    plant's run summary (its ``summary_file``: data, not log text), ``cpu`` (CPU s per node while the
    plant ran) and, with ``record``, ``recorded`` (the bag's metadata.yaml message count) and ``bag``."""
    summary_file, bag = out / "plant_summary.json", out / "bag"
    graph = GraphRunner(out, DomainLease.held(domain), extra_env, label=f"bench {law} run")
    client, cpu = None, {}
    try:
        if live:   # the live view with a client subscribed to every channel, as the Foxglove app with our layout
            port = free_port()
            graph.start("foxglove", "foxglove_node", ["-p", f"port:={port}"])
            client = LiveClient(f"ws://127.0.0.1:{port}")
            if not client.connected.wait(60):
                raise RuntimeError(f"no live view:\n{graph.tail('foxglove', 40)}")
        graph.start_run(law, controller=list(controller_args), observers=int(live),
                        recorder=["-p", f"output:={bag}", *recorder_args] if record else None,
                        plant=["-p", f"duration:={duration}", "-p", f"summary_file:={summary_file}", *plant_args],
                        pin=pin)

        started = time.monotonic()

        def sample() -> None:   # the last CPU sample before the end; the first once the plant steps
            cpu.update({role: cpu_seconds(p.pid) for role, p in graph.procs.items()})
            if rss is not None and (not rss or time.monotonic() - started - rss[-1][0] >= 5.0):
                rss.append((time.monotonic() - started, {role: rss_bytes(p.pid) for role, p in graph.procs.items()}))
            if not first and summary_file.is_file():
                try:
                    steps = json.loads(summary_file.read_text()).get("steps") or 0
                except (OSError, ValueError):
                    return
                if steps > 0:
                    first.update(cpu, steps=steps)
        first: dict = {}
        summary = graph.wait_plant(summary_file, duration, 120 + 20 * duration, on_tick=sample)
    finally:
        graph.stop()
        if client is not None:
            client.close()
    summary["cpu"], summary["pinned"] = cpu, graph.pinned
    if first and (summary.get("steps") or 0) > first["steps"]:   # start-up (imports, discovery) left out
        steps = summary["steps_after_first"] = summary["steps"] - first["steps"]
        summary["cpu_first"] = {k: v for k, v in first.items() if k != "steps"}
        summary["cpu_us_per_period"] = 1e6 * sum(cpu[k] - first.get(k, 0.0) for k in cpu) / steps
    if live:
        summary["live_messages"] = sum(len(v) for v in client.messages.values())
    if record:
        info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
        summary["recorded"] = info["message_count"]
        summary["bag"] = str(bag)
    return summary


def cpu_row(label: str, r: dict) -> str:
    """A run's CPU per process (% of one core from the plant's first step to its end: start-up, imports
    and discovery left out) and the whole graph's CPU per control period (us, summed over its
    processes over the same stretch: what a period costs the machine, whatever the rate)."""
    first, steps = r.get("cpu_first") or {}, r.get("steps_after_first")
    wall = (r["wall_s"] or 1.0) * (steps / r["steps"] if steps and r["steps"] else 1.0)
    parts = ", ".join(f"{name} {100 * (s - first.get(name, 0.0)) / wall:.0f} %" for name, s in sorted(r["cpu"].items()))
    per_period = r.get("cpu_us_per_period")
    return f"| {label} | {parts} | {'n/a' if per_period is None else f'{per_period:,.0f}'} |"


def realtime_figures(r: dict, period: float = 1e-3) -> dict:
    """The issue's four realtime figures from a run summary."""
    steps = r["steps"]
    return {"on_time": 1 - r["late_fraction"], "published": min(1.0, r["published_states"] / steps),
            "answered": r["answered_in_period"] / max(1, r["published_states"]),
            "p50": r.get("latency_p50_ms"), "p99": r.get("latency_p99_ms"), "max": r.get("latency_max_ms")}


def recorder_flood(domain: int, rate: float = 25_000.0, seconds: float = 4.0) -> dict:
    """Publish JointState at ``rate`` msg/s for ``seconds`` to a recorder; count what it wrote."""
    import rclpy
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    from ..nodes.common import STATE_QOS  # rclpy: only when a graph runs
    env = graph_env(domain)
    with tempfile.TemporaryDirectory() as tmp:
        rec = start_node("recorder_node", ["-p", f"output:={tmp}/bag", "-p", "topics:=[/joint_states]"], env,
                         Path(tmp) / "rec.log")
        ctx = rclpy.Context()
        rclpy.init(context=ctx, domain_id=domain)
        node = rclpy.create_node("bench_flood", context=ctx)
        pub = node.create_publisher(JointState, "/joint_states", STATE_QOS)
        data = serialize_message(JointState(name=["joint1", "joint2", "joint3"], position=[0.1] * 3,
                                            velocity=[0.2] * 3, effort=[0.3] * 3))
        deadline = time.monotonic() + 30
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)
        sent, start = 0, time.perf_counter()
        total = int(rate * seconds)
        while sent < total:
            due = start + sent / rate
            if time.perf_counter() < due:
                time.sleep(max(0.0, due - time.perf_counter()))
            for _ in range(50):
                pub.publish(data)
                sent += 1
        achieved = sent / (time.perf_counter() - start)
        time.sleep(1.0)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        stop([rec], timeout=30)
        info = yaml.safe_load((Path(tmp) / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return {"sent": sent, "recorded": info["message_count"], "rate": achieved}


def replay(domain: int, bag: str, rate: float = 4.0) -> dict:
    """``ftc-ros play BAG --rate R`` to a recorder: messages received and the replay's wall span."""
    from mcap.reader import make_reader

    env = graph_env(domain)
    with open(mcap_path(bag), "rb") as f:
        stats = make_reader(f).get_summary().statistics
    span = ns_to_seconds(stats.message_end_time - stats.message_start_time)
    with tempfile.TemporaryDirectory() as tmp:
        rec = start_node("recorder_node", ["-p", f"output:={tmp}/bag"], env, Path(tmp) / "rec.log")
        res = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "play", str(bag), "--rate", str(rate),
                              "--wait-for-subscribers", "1", "--report", f"{tmp}/play.yaml"], env=env,
                             capture_output=True, text=True, timeout=300)
        stop([rec], timeout=30)
        if res.returncode != 0:
            raise RuntimeError(res.stderr[-2000:])
        played = yaml.safe_load(Path(f"{tmp}/play.yaml").read_text())
        info = yaml.safe_load((Path(tmp) / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return {"messages": stats.message_count, "sent": played["sent"], "received": info["message_count"],
            "span": span, "wall": played["wall_s"], "target": span / rate}


def run_ros_bench(duration: float = 5.0, realtime_s: float = 60.0, plot: Path | None = None) -> str:
    """Every ROS benchmark, one graph after another on one domain: ROS_DOMAIN_ID when set, else a
    free one reserved for the bench."""
    lease = DomainLease.reserve(requested_domain())
    try:
        with tempfile.TemporaryDirectory(prefix="ftc_ros_bench_") as tmp:
            return _ros_bench(Path(tmp), lease.domain, duration, realtime_s, plot)
    finally:
        lease.release()


def _ros_bench(tmp: Path, domain: int, duration: float, realtime_s: float, plot: Path | None) -> str:
    rows, cpu_rows = [], ["| run | CPU per process (% of one core over the run) | graph CPU per period, summed "
                          "over its processes [us] |", "| --- | --- | --- |"]
    avail = machine_availability(5.0)
    rows += [f"Machine: a busy thread that never sleeps found {100 * avail['late_fraction']:.1f} % of 1 ms periods "
             f"taken from it in 5 s (max gap {avail['max_gap_ms']:.0f} ms, {avail['gaps_over_5ms']} gaps over "
             "5 ms): the ceiling of any 1 kHz loop on this machine.", ""]
    pair_rows, rt = lockstep_pairs(domain, tmp, duration, cpu_rows)
    ceiling = MachineCeiling(1e-3, avail["late_fraction"], avail["max_gap_ms"], 1e3 / rt, None,
                             "a bare round trip between processes (mean)")
    rows[1:1] = ["", f"Feasibility (run/machine.py's rule): {ceiling.line()}."]
    rows += pair_rows
    rows += step_rows(domain, tmp, duration)
    rows += publish_cost_rows(domain)
    rows += ["", "| recorder (`nn_stsmc` lockstep), alternating pairs | without [steps/s] | with [steps/s] | "
             "slowdown | recorded msg/s |", "| --- | --- | --- | --- | --- |"]
    for i in range(3):
        base = run_loop(domain, tmp / f"pair{i}a", "nn_stsmc", duration)
        rec = run_loop(domain, tmp / f"pair{i}b", "nn_stsmc", duration, record=True)
        rows.append(f"| pair {i + 1} | {base['steps_per_s']:,.0f} | {rec['steps_per_s']:,.0f} | "
                    f"{1 - rec['steps_per_s'] / base['steps_per_s']:.1%} | {rec['recorded'] / rec['wall_s']:,.0f} |")
        if i == 0:
            cpu_rows.append(cpu_row("lockstep `nn_stsmc` with recorder", rec))
    rows += live_rows(domain, tmp, duration, cpu_rows)
    figures = {}
    if realtime_s > 0:
        r = run_loop(domain, tmp / "rt", "nn_stsmc", realtime_s, ["-p", "mode:=realtime"], record=True)
        f = figures["nn_stsmc"] = realtime_figures(r)
        cpu_rows.append(cpu_row(f"realtime `nn_stsmc` {realtime_s:g} s with recorder", r))
        rows += ["", f"Realtime at 1 kHz for {realtime_s:g} s (`nn_stsmc`, recorder on): {r['steps']} periods in "
                 f"{r['wall_s']:.1f} s (real-time factor {r['real_time_factor']:.3f}, policy `{r['policy']}`); "
                 f"**{100 * f['on_time']:.1f} % of wall periods stepped on time** (machine ceiling "
                 f"{100 * (1 - avail['late_fraction']):.1f} %); {100 * f['published']:.1f} % of periods published a "
                 f"state; {100 * f['answered']:.1f} % of states answered before the next period; command latency "
                 f"p50 {f['p50']:.3f} ms, p99 {f['p99']:.3f} ms, max {f['max']:.1f} ms; safety brake steps "
                 f"{r['brake_steps']}; {r['recorded']} messages recorded."]
        rows += ["", "| law | realtime 20 s: on time | p99 latency [ms] | MSE realtime / lockstep, joints 1-3 |",
                 "| --- | --- | --- | --- |"]
        rows += realtime_mse_rows(domain, tmp, figures)
        rows += realtime_variant_rows(domain, tmp)
    rows += ["", "| recorder flood | sent | recorded | msg/s |", "| --- | --- | --- | --- |"]
    for rate in (20_000.0, 40_000.0):
        fl = recorder_flood(domain, rate)
        rows.append(f"| JointState at {rate:,.0f} msg/s for 4 s | {fl['sent']:,} | {fl['recorded']:,} | "
                    f"{fl['rate']:,.0f} |")
    paper = run_loop(domain, tmp / "paper", "nn_stsmc", 20.0, record=True)
    rows += ["", "| `ftc-ros play` of a 20 s paper bag | messages | sent | received by a recorder | wall s | "
             "target s (span / rate) | off by |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for rate in (2.0, 4.0):
        pl = replay(domain, paper["bag"], rate)
        rows.append(f"| `--rate {rate:g}` | {pl['messages']:,} | {pl['sent']:,} | {pl['received']:,} | "
                    f"{pl['wall']:.2f} | {pl['target']:.2f} | {100 * (pl['wall'] / pl['target'] - 1):+.1f} % |")
    avail2 = machine_availability(5.0)
    rows += ["", f"Machine again at the end: {100 * avail2['late_fraction']:.1f} % of 1 ms periods taken from a busy "
             f"thread (max gap {avail2['max_gap_ms']:.0f} ms).", "", "Where the time goes:", "", *cpu_rows]
    if plot and figures:
        plot_realtime(figures, avail, plot)
        rows += ["", f"![realtime]({plot.name})"]
    return "\n".join(rows)


def lockstep_pairs(domain: int, tmp: Path, duration: float, cpu_rows: list[str], pairs: int = 3,
                   laws: tuple[str, ...] = ("ftsmc", "nn_stsmc")) -> tuple[list[str], float]:
    """Lockstep with the recorder in its gate against the bare round trip, in ``pairs`` rounds of
    (round trip, the nodes' own round trip, each law's lockstep run unpinned and pinned): each ratio
    from neighbours in time, and their spread (the round trip alone moves by more than the gap from
    one minute to the next). Pinned: ``ftc-ros experiment --pin``'s placement (the ping-pong on one
    CPU, the recorder on another). Returns the rows and the first round trip (round trips / s)."""
    variants = [(law, pin) for law in laws for pin in (False, True)]
    head = " | ".join(f"`{law}`{' pinned' if pin else ''} [steps/s] | ratio" for law, pin in variants)
    rows = [f"| round | bare round trip [/s] | the nodes' round trip [/s] | {head} |",
            "| --- | --- | --- |" + " --- | --- |" * len(variants)]
    ratios: dict[tuple[str, bool], list[float]] = {v: [] for v in variants}
    fast: dict[tuple[str, bool], list[float]] = {v: [] for v in variants}
    first = None
    for i in range(pairs):
        rt, rt_raw = echo_rate(domain), echo_rate(domain, raw=True)
        first = first or rt
        cells = []
        for law, pin in variants:
            r = run_loop(domain, tmp / f"pair_{law}{i}{'p' * pin}", law, duration, record=True, pin=pin)
            ratios[law, pin].append(r["steps_per_s"] / rt)
            fast[law, pin].append(r["steps_per_s"] / rt_raw)
            cells.append(f"{r['steps_per_s']:,.0f} | {ratios[law, pin][-1]:.2f}")
            if i == 0:
                where = f", pinned {r['pinned']}" if pin else ""
                cpu_rows.append(cpu_row(f"lockstep `{law}` with recorder{where}, {r['steps_per_s']:,.0f} steps/s", r))
        rows.append(f"| {i + 1} | {rt:,.0f} | {rt_raw:,.0f} | {' | '.join(cells)} |")

    def spread(values: list[float]) -> str:
        return f"median {sorted(values)[len(values) // 2]:.2f} (range {min(values):.2f}-{max(values):.2f})"

    def summary(by: dict) -> str:
        return "; ".join(f"`{law}`{' pinned' if pin else ''} {spread(by[law, pin])}" for law, pin in variants)
    rows += ["", "Lockstep (4 processes: plant, controller, trajectory, recorder in the gate) over the bare round "
             f"trip (2 processes, rclpy's default executor and message objects), over {pairs} rounds: "
             f"{summary(ratios)}. Over the nodes' own round trip (EventsExecutor, CDR bytes: the floor of a step's "
             f"two DDS hops): {summary(fast)}."]
    return rows, first


def step_rows(domain: int, tmp: Path, duration: float, law: str = "nn_stsmc") -> list[str]:
    """Where a lockstep step goes: one run (recorder on) with ``FTC_ROS_TIMELINE``, its marks put on one
    time line (:func:`ftc_ros.run.timeline.step_breakdown`), and what its critical path leaves the nodes'
    work at 0.6x a bare round trip measured just before (:func:`ftc_ros.run.timeline.ratio_budget`)."""
    out = tmp / "timeline"
    out.mkdir(parents=True, exist_ok=True)
    round_trip = echo_rate(domain)
    r = run_loop(domain, out, law, duration, record=True, extra_env={ENV: str(out / "tl")})
    rows = ["", f"| where a lockstep step goes (`{law}`, recorder on, {r['steps_per_s']:,.0f} steps/s; "
            "`FTC_ROS_TIMELINE`) | median [us] | mean [us] | p90 [us] |", "| --- | --- | --- | --- |"]
    marks = load(out / "tl_plant.npz"), load(out / "tl_controller.npz")
    rows += [f"| {label} | {median:,.1f} | {mean:,.1f} | {p90:,.1f} |"
             for label, median, mean, p90 in step_breakdown(*marks)]
    rows += ["", ratio_budget(critical_path(*marks), round_trip)]
    return rows


def live_rows(domain: int, tmp: Path, duration: float, cpu_rows: list[str], pairs: int = 3) -> list[str]:
    """The live view's cost on the lockstep loop (foxglove_node with a client subscribed to every
    channel), in alternating pairs like the recorder's."""
    try:
        import websockets  # noqa: F401

    except ImportError as exc:
        return ["", f"live view: not measured ({exc.name} not installed)"]
    rows = ["", "| live view (`nn_stsmc` lockstep, foxglove_node + a client on every channel), alternating pairs | "
            "without [steps/s] | with [steps/s] | slowdown | messages to the client / s |",
            "| --- | --- | --- | --- | --- |"]
    for i in range(pairs):
        base = run_loop(domain, tmp / f"live{i}a", "nn_stsmc", duration)
        live = run_loop(domain, tmp / f"live{i}b", "nn_stsmc", duration, live=True)
        rows.append(f"| pair {i + 1} | {base['steps_per_s']:,.0f} | {live['steps_per_s']:,.0f} | "
                    f"{1 - live['steps_per_s'] / base['steps_per_s']:.1%} | "
                    f"{live['live_messages'] / live['wall_s']:,.0f} |")
        if i == 0:
            cpu_rows.append(cpu_row("lockstep `nn_stsmc` with the live view", live))
    return rows


def realtime_mse_rows(domain: int, tmp: Path, figures: dict) -> list[str]:
    """Each law 20 s in realtime with the recorder; its bag's MSE against the lockstep numbers."""
    rows = []
    for law in PAPER_LAWS:
        r = run_loop(domain, tmp / f"rt_{law}", law, 20.0, ["-p", "mode:=realtime"], record=True)
        ours = read_run(r["bag"]).metrics()["mse"]
        lock = simulate(Scenario.paper(law)).metrics()["mse"]   # bit-identical to lockstep over ROS (tested)
        f = realtime_figures(r)
        figures.setdefault(law, f)
        ratios = " / ".join(f"{ours[j] / lock[j]:.2f}" for j in lock)
        rows.append(f"| `{law}` | {100 * f['on_time']:.1f} % | {f['p99']:.2f} | {ratios} |")
    return rows


def realtime_variant_rows(domain: int, tmp: Path) -> list[str]:
    """`nn_stsmc` 20 s in realtime with the recorder: the defaults against the old catch-up policy
    and against normal scheduling, one after another."""
    lock = simulate(Scenario.paper("nn_stsmc")).metrics()["mse"]
    rows = ["", "| realtime 20 s, `nn_stsmc`, recorder on | on time | p99 latency [ms] | brake steps | "
            "MSE realtime / lockstep, joints 1-3 |", "| --- | --- | --- | --- | --- |"]
    variants = [("defaults (`realtime_policy: slip`, `thread_priority: 50`)", [], []),
                ("`realtime_policy:=catch_up`", ["-p", "realtime_policy:=catch_up"], []),
                ("`thread_priority:=0` (plant and controller)", ["-p", "thread_priority:=0"],
                 ["-p", "thread_priority:=0"])]
    for i, (label, plant_args, ctrl_args) in enumerate(variants):
        r = run_loop(domain, tmp / f"variant{i}", "nn_stsmc", 20.0, ["-p", "mode:=realtime", *plant_args],
                     record=True, controller_args=ctrl_args)
        ours, f = read_run(r["bag"]).metrics()["mse"], realtime_figures(r)
        ratios = " / ".join(f"{ours[j] / lock[j]:.3g}" for j in lock)
        rows.append(f"| {label} | {100 * f['on_time']:.1f} % | {f['p99']:.2f} | {r['brake_steps']} | {ratios} |")
    return rows


def memory_rows(seconds: float = 600.0, settle: float = 60.0, recorder_args: tuple[str, ...] = ()) -> list[str]:
    """RSS of every node over a realtime run with the recorder: after ``settle`` s (imports, discovery,
    the first chunks) against the end; no node may hold per-message state for the whole run."""
    samples: list = []
    lease = DomainLease.reserve(requested_domain())
    try:
        with tempfile.TemporaryDirectory(prefix="ftc_ros_bench_") as tmp:
            print(f"memory: a {seconds:g} s realtime run with the recorder, RSS every 5 s ...", file=sys.stderr,
                  flush=True)
            run_loop(lease.domain, Path(tmp), "nn_stsmc", seconds, ["-p", "mode:=realtime"], record=True,
                     rss=samples, recorder_args=list(recorder_args))
    finally:
        lease.release()
    base = next((s for t, s in samples if t >= settle), samples[-1][1])
    end_t, end = samples[-1]
    rows = [f"| memory: `nn_stsmc` realtime with the recorder, {end_t:.0f} s wall | RSS at {settle:g} s [MB] | "
            f"RSS at the end [MB] | growth [MB] | growth per minute [MB] |", "| --- | --- | --- | --- | --- |"]
    for role in sorted(end):
        if role in base and end[role] and base[role]:
            grow = (end[role] - base[role]) / 1e6
            rows.append(f"| {role} | {base[role] / 1e6:.1f} | {end[role] / 1e6:.1f} | {grow:+.2f} | "
                        f"{60 * grow / max(end_t - settle, 1e-9):+.3f} |")
    return rows


def plot_realtime(figures: dict, avail: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    laws = list(figures)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    x = range(len(laws))
    for k, (key, label) in enumerate((("on_time", "stepped on time"), ("published", "state published"),
                                      ("answered", "answered in the period"))):
        a.bar([i + 0.27 * (k - 1) for i in x], [100 * figures[law][key] for law in laws], 0.27, label=label)
    a.axhline(100 * (1 - avail["late_fraction"]), color="k", ls="--", lw=1, label="machine ceiling (busy thread)")
    a.axhline(99, color="r", ls=":", lw=1, label="issue target 99 %")
    a.set_xticks(list(x), laws)
    a.set_ylim(80, 100.5)
    a.set_ylabel("% of 1 ms periods")
    a.legend(fontsize=7, loc="lower left")
    b.bar(laws, [figures[law]["p99"] for law in laws], color="tab:purple")
    b.axhline(2.0, color="r", ls=":", lw=1, label="target p99 < 2 ms")
    b.set_ylabel("p99 state-to-command latency [ms]")
    b.legend(fontsize=7)
    fig.suptitle("Realtime at 1 kHz, recorder on (ftc-ros bench ros)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    t0 = time.time()
    print(run_ros_bench(realtime_s=float(sys.argv[1]) if len(sys.argv) > 1 else 60.0))
    print(f"\n({time.time() - t0:.0f} s)")

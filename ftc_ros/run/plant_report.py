"""What the plant says about itself, as data: the contract's ``/fault_status`` values (``plant: actuator
fault`` and ``plant: run``), built from the run's summary and the faults' rows. No ROS here: the plant
node wraps these in ``diagnostic_msgs`` (levels ``OK``, ``WARN``, ``ERROR`` by name).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: ``plant: run`` values taken from the summary as they are, in the contract's order (status key, summary key).
RUN_COUNTERS = (("steps", "steps"), ("published_states", "published_states"), ("refused_commands", "refused"),
                ("stale_commands", "stale"), ("future_commands", "future"), ("duplicate_commands", "duplicate"),
                ("foreign_commands", "foreign"), ("contested_commands", "contested"), ("brake_steps", "brake_steps"))
#: Realtime timing values, written with 6 significant digits where the summary has them.
REALTIME_FIGURES = ("late_fraction", "real_time_factor", "latency_p50_ms", "latency_p99_ms", "latency_max_ms",
                    "on_time_vs_ceiling")


@dataclass
class Report:
    """One diagnostic status: its level (``OK``, ``WARN``, ``ERROR``), message and key-value pairs (a key
    repeats once per fault)."""

    level: str
    message: str
    values: list[tuple[str, str]] = field(default_factory=list)


def fault_report(rows: list[dict[str, Any]], names: list[str], uncertainty: bool) -> Report:
    """``plant: actuator fault``: per configured fault (the last one's level and message), its joint, state,
    onset, kind, rho and bias; and whether Eq. 46's uncertainty is on."""
    report, values = Report("OK", "no fault configured"), []
    for r in rows:
        joint, kind = names[r["joint"]], r.get("kind", "actuator")
        if r["active"]:
            report.level = "WARN"
            report.message = {"locked": f"{joint} locked by its brake", "free": f"{joint} swings free: no torque"}.get(
                kind, f"fault active on {joint}: rho={r['rho']:.4g}, bias={r['bias']:.4g} Nm")
        else:
            report.level = "OK"
            report.message = f"{'lock' if kind == 'locked' else 'fault'} armed on {joint}, onset at t={r['onset']:g} s"
        values += [("joint", joint), ("active", str(r["active"]).lower()), ("onset", f"{r['onset']:.9g}"),
                   ("kind", kind), ("rho", f"{r.get('rho', 0.0):.9g}"), ("bias", f"{r.get('bias', 0.0):.9g}")]
    report.values = [*values, ("uncertainty", "on" if uncertainty else "off")]
    return report


def run_report(s: dict[str, Any], topic: str, publishers: list[str], holding: bool) -> Report:
    """``plant: run`` from the run's summary ``s``: ERROR while the command topic is contested, WARN while the
    brake holds or several nodes publish commands; the contract's keys."""
    mode, contested = s["mode"], s.get("contested_by") or []
    if contested:
        level, message = "ERROR", (f"brake: {len(contested)} publishers of {topic} ({', '.join(contested)}): "
                                   "no command applied until one remains")
    elif holding:
        level, message = "WARN", f"brake: holding the arm ({s['hold_reason']})"
    elif len(publishers) > 1:
        level, message = "WARN", (f"{mode}: running; {len(publishers)} publishers of {topic} "
                                  f"({', '.join(publishers)}), following {s['followed_source']!r}")
    else:
        level, message = "OK", f"{mode}: {s['state']}"
    values: dict[str, Any] = {"mode": mode, "brake": str(holding).lower(), "state": s["state"],
                              "hold_reason": s["hold_reason"], "time": f"{s['time']:.9g}"}
    values |= {key: s[name] for key, name in RUN_COUNTERS}
    values |= {"command_publishers": len(publishers), "followed_source": s["followed_source"] or ""}
    if "saturated_time_s" in s:
        values |= {"saturated_time_s": f"{s['saturated_time_s']:.6g}",
                   "peak_demand_nm": " ".join(f"{v:.4g}" for v in s["peak_demand_nm"]),
                   "effort_limits_nm": " ".join(f"{v:.4g}" for v in s["effort_limits_nm"])}
    if mode == "realtime":
        values |= {"deadline_misses": s["deadline_misses"], "answered_in_period": s["answered_in_period"]}
        values |= {key: f"{s[key]:.6g}" for key in REALTIME_FIGURES if s.get(key) is not None}
        if "machine" in s:
            values |= {"machine_verdict": s["machine"]["verdict"],
                       "on_time_ceiling": f"{s['machine']['on_time_ceiling']:.6g}"}
    return Report(level, message, [(k, str(v)) for k, v in values.items()])


def node_summary(run: dict[str, Any], gate: dict[str, Any], published: int, names: list[str], topic: str,
                 publishers: list[str], seen: dict[str, list[str]], ceiling=None) -> dict[str, Any]:
    """The run summary (``summary_file``): the run's counters and timing (``run``), the lockstep gate's, the
    states sent, the publishers of commands now and the most of commands and states seen at once, and, in
    realtime, the loop against the machine's ceiling measured at the start (``run.machine``)."""
    out = {**run, **gate, "published_states": published, "joint_names": names, "command_publishers": publishers,
           "command_publishers_seen": seen.get(topic, []), "state_publishers_seen": seen.get("/joint_states", [])}
    if ceiling is not None:
        out["machine"] = ceiling.as_dict()
        late = out.get("late_fraction")
        out["on_time_vs_ceiling"] = (None if late is None or not ceiling.on_time_ceiling
                                     else (1.0 - late) / ceiling.on_time_ceiling)
    return out


def change_lines(names: set[str], change, sensor_on: bool, joint_names: list[str], t: float) -> list[str]:
    """The log lines of an accepted ``ros2 param set /plant`` (``change``: a
    :func:`~ftc_ros.run.scenario.plant_change`), one per model it replaced, at sim time ``t``."""
    at, lines = f"at t={t:g} s", []
    if any(n.startswith("sensor.") for n in names):
        lines.append(f"encoder model {at}: {'on' if sensor_on else 'off'}")
    if any(n.startswith("actuator.") for n in names):
        lines.append(f"actuator saturation {at}: "
                     f"{'off' if change.saturation is None else change.saturation.tolist()} Nm")
    if any(n.startswith(("fault.", "fault2.", "uncertainty.")) for n in names):
        rows = [dict(r, joint=joint_names[r["joint"]]) for r in change.faults.status(t)]
        lines.append(f"fault/uncertainty updated {at}: {rows}")
    return lines


def summary_line(s: dict[str, Any]) -> str:
    """The run summary's line in the log at the end."""
    rate = f"{s['steps_per_s']:.1f}" if s["steps_per_s"] else "-"
    return (f"run summary: {s['steps']} steps in {s['wall_s']:.3f} s wall ({rate} steps/s), "
            f"{s['published_states']} states published, {s['refused']} commands refused")

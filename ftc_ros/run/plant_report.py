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

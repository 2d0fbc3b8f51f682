"""docs/world.md's tables: the paper's scenario under the TX60L's torque limits and under encoder noise,
and (from the tables of the two link sweeps it names) the MSE against link delay and loss.

Usage: python scripts/world_tables.py   (about 20 s, plus the link sweeps' tables if present)
"""

import json
import subprocess
import sys
from pathlib import Path


def sim(*args):
    out = subprocess.run([sys.executable, "-m", "ftc_ros.cli", "simulate", "--json", *args], capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out)["runs"]


print("## TX60L limits")
for r in sim("--params-file", "config/paper_tx60l_limits.yaml"):
    print(r["control_law"], {k: f"{v:.3e}" for k, v in r["mse"].items()}, "max|e| after the fault",
          f"{max(r['max_abs_error_after_fault'].values()):.3g}", "saturated s", r.get("saturated_time_s"),
          "peak demand", r.get("peak_demand_nm"), "diverged", r["diverged"])
print("## noise")
for sd in ("0.0001", "0.001"):
    for r in sim("--set", "sensor.enabled=true", "--set", f"sensor.noise_sd={sd}"):
        print(sd, r["control_law"], {k: f"{v:.3e}" for k, v in r["mse"].items()})

LAWS = ("ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc")
delay, loss = Path("studies/link-delay/runs.csv"), Path("studies/link-loss/runs.csv")
if delay.exists() and loss.exists():   # ftc-ros sweep --laws ... --grid link.* (docs/world.md)
    from ftc_ros.studies.runner import read_table
    d = read_table(delay)
    print("## link delay (periods = ms)")
    for law in LAWS:
        print(law, [f"{r['mse_sum']:.2e}{' diverged' if r['diverged'] else ''}" for x in (0, 1, 2, 5, 10)
                    for r in d if r["law"] == law and int(r["p.link.state_delay_periods"]) == x])
    print("## link loss (state drop, command drop)")
    for r in sorted(read_table(loss), key=lambda r: (r["law"], r["p.link.state_drop"], r["p.link.command_drop"])):
        print(r["law"], r["p.link.state_drop"], r["p.link.command_drop"], f"{r['mse_sum']:.2e}", r["diverged"])

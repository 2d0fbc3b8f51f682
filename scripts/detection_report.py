"""docs/world.md's detection table from a study table with detect.* columns.

Usage: python scripts/detection_report.py studies/detection/runs.csv
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ftc_ros.studies.runner import read_table


def main(table: str) -> None:
    rows = [r for r in read_table(Path(table)) if not r.get("error")]
    print("| law (source) | draws | detected | the faulty joint first | delay median / 95th pct [s] | "
          "false alarms (before the onset) | missed |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for law, source in (("aftc_stsmc", "observer"), ("nn_stsmc", "nn")):
        mine = [r for r in rows if r["law"] == law]
        hit = [r for r in mine if r.get("detect.delay") not in (None, "") and not r["false_alarm"]]
        right = [r for r in hit if r["detect.joint"] == r["p.fault.joint"]]
        false = [r for r in mine if r["false_alarm"]]
        delays = np.array([float(r["detect.delay"]) for r in hit])
        missed = len(mine) - len(hit) - len(false)
        d = f"{np.median(delays):.3f} / {np.percentile(delays, 95):.3f}" if delays.size else "n/a"
        print(f"| {law} ({source}) | {len(mine)} | {len(hit) / len(mine):.0%} | {len(right) / max(1, len(hit)):.0%} "
              f"| {d} | {len(false)} | {missed} |")


if __name__ == "__main__":
    main(sys.argv[1])

"""docs/performance-notes.md's table of study draws on both engines beside q1(0) moved by rounding errors.

Usage: python scripts/engine_round_off.py STUDY.yaml LAW K [K ...]

Each draw K (grid point 0) of the study is simulated on Pinocchio, on the serial engine, and on
Pinocchio with q1(0) moved by +1e-14, -1e-14 and +2e-14 rad; the row is each run's MSE summed over
the joints: whether the engines differ by more than a rounding error of the initial state does.
"""

from __future__ import annotations

import argparse
import sys

from ftc_ros.cli.core_commands import robot_base
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.studies.study import joint_count, load_study, run_parameters

SHIFTS = (1e-14, -1e-14, 2e-14)


def mse_sum(params: dict) -> float:
    return float(sum(simulate(Scenario.from_params(params)).metrics()["mse"].values()))


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    study = load_study(argv[0])
    study.laws = [argv[1]]
    configs = {c["k"]: c for c in study.configurations() if c["point"] == 0}
    base = {**robot_base(argparse.Namespace(params_file=study.params_file or None, robot=None)), **study.settings}
    print("| draw | Pinocchio | serial | " + " | ".join(f"Pinocchio, q1(0) {d:+g} rad" for d in SHIFTS) + " |")
    print("| --- " * (3 + len(SHIFTS)) + "|")
    for k in (int(a) for a in argv[2:]):
        p = run_parameters(base, configs[k], joint_count(base))
        q0 = list(p.get("initial_positions") or [0.0] * joint_count(base))
        cells = [mse_sum(p), mse_sum({**p, "engine": "serial"})]
        cells += [mse_sum({**p, "initial_positions": [q0[0] + d, *q0[1:]]}) for d in SHIFTS]
        print(f"| {k} | " + " | ".join(f"{v:.3g}" for v in cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Digests of the numbers a refactor must not move (issue 29, item 8): ``simulate``'s arrays and MSEs
for every registered law (and with a switch, an event and a gain change), and the per-run rows of
the benchmark suite at a few draws. Write them before a change, compare after:

    python scripts/numbers_digest.py > before.json
    ... change ...
    python scripts/numbers_digest.py | diff before.json -

The digests are of the raw float64 bytes: equal digests are equal numbers, bit for bit.
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np

from ftc_ros.laws import LAWS
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

DURATION = 8.0
VARIANTS = {
    "paper": {},
    "switch": {"events": ["6.0:/controller:control_law=aftc_stsmc"]},
    "gain": {"events": ["5.5:/controller:nn_stsmc.eta=0.001", "6.5:/plant:fault.enabled=false"]},
}


def digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def simulate_digests() -> dict:
    out = {}
    for law in LAWS:
        for variant, extra in VARIANTS.items():
            r = simulate(Scenario.paper(law, duration=DURATION, **extra))
            out[f"{law}/{variant}"] = {"arrays": digest(r.q, r.qd, r.tau_cmd, r.tau_delivered),
                                       "mse": r.metrics()["mse"], "detections": r.detections}
    return out


#: The columns of a suite-v2 row as it ran (issue 28 adds failed, chatter, the limits' and detection's: not digested).
V2_COLUMNS = {"id", "scenario", "law", "k", "error", "refused", "diverged", "mse", "peak_after", "settling_s",
              "rms_torque", "tv_per_s", "saturated_s", "detect_delay_s", "isolated"}


def suite_digests(draws: int = 2, duration: float = 4.0) -> dict:
    from ftc_ros.arm.resources import share_dir
    from ftc_ros.studies.benchmark import load_suite, run_benchmark
    suite = load_suite(share_dir() / "benchmark" / "suite-v2", draws, duration)
    result = run_benchmark(suite, list(LAWS), 0, None, table=None, suite_name="suite-v2")
    rows = sorted(result["runs"], key=lambda r: (r["scenario"], r["law"], r.get("k", 0)))
    keep = [{k: v for k, v in r.items() if k in V2_COLUMNS or k.startswith("p.")} for r in rows]
    return {"rows": len(keep), "digest": hashlib.sha256(json.dumps(keep, sort_keys=True, default=str).encode())
            .hexdigest()[:16]}


if __name__ == "__main__":
    report = {"simulate": simulate_digests()}
    if "--suite" in sys.argv:
        report["suite-v2"] = suite_digests()
    print(json.dumps(report, indent=1, sort_keys=True))

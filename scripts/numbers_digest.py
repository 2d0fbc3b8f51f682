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


#: Rows with something of their own (encoders, a link, torque limits, a locked joint, a brake), run by
#: ``simulate`` and together as one batch (``simulate_batch``) for a few laws.
DEVICE_ROWS = [
    {"fault.onset": 0.4, "sensor.enabled": True, "sensor.noise_sd": 1e-4, "sensor.velocity_noise_sd": 1e-3,
     "sensor.seed": 7},
    {"fault.onset": 0.35, "link.state_delay_periods": 2, "link.command_drop": 0.05, "link.seed": 3},
    {"fault.onset": 0.5, "actuator.saturate": True, "actuator.effort_limits": [126.0, 47.0, 32.0]},
    {"fault.onset": 0.6, "fault.kind": "locked", "fault.joint": "joint3"},
    {"fault.onset": 0.3, "fault.bias.amplitude": 400.0, "safety.velocity_factor": 1.05},
]
DEVICE_LAWS = ("ftsmc", "pftc_stsmc", "nn_stsmc")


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


def device_digests(duration: float = 1.5) -> dict:
    from ftc_ros.run.batch import simulate_batch
    out = {}
    for law in DEVICE_LAWS:
        scenarios = [Scenario.paper(law, duration=duration, **extra) for extra in DEVICE_ROWS]
        for how, results in (("simulate", [simulate(s) for s in scenarios]), ("batch", simulate_batch(scenarios))):
            for i, r in enumerate(results):
                arrays = [r.q, r.qd, r.tau_cmd, r.tau_delivered] + ([r.q_measured] if r.q_measured is not None else [])
                out[f"{law}/{how}/{i}"] = {"arrays": digest(*arrays), "brake_steps": r.run.get("brake_steps"),
                                           "state": r.run.get("state"), "steps": r.run.get("steps")}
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
    report = {"simulate": simulate_digests(), "devices": device_digests()}
    if "--suite" in sys.argv:
        report["suite-v2"] = suite_digests()
    print(json.dumps(report, indent=1, sort_keys=True))

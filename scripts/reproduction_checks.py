"""The numbers docs/reproduction.md quotes about the surfaces and the relay (issue 28, item 8): per law
of the paper max |S| per joint and the share of samples with a |S_i| >= 0.8 (Remark 2's bound), and the
literal PFTC S-TSMC beside its boundary-layer variant (MSE, chatter, error before the fault).

    python scripts/reproduction_checks.py
"""

from __future__ import annotations

import numpy as np

from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate


def main() -> None:
    for law in ("ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc"):
        r = simulate(Scenario.paper(law))
        s = np.abs(np.asarray(r.signals["S"]))
        over = s.max(axis=1) >= 0.8
        first = f", first at t = {r.t[np.argmax(over)]:.2f} s" if over.any() else ""
        print(f"{law}: max |S| {np.round(s.max(axis=0), 3).tolist()}, samples with a |S_i| >= 0.8: "
              f"{over.mean():.1%}{first}")
    for law in ("pftc_stsmc", "pftc_stsmc_bl"):
        r = simulate(Scenario.paper(law))
        d = np.diff(r.tau_cmd, axis=0)
        mse = " / ".join(f"{v:.2e}" for v in r.metrics()["mse"].values())
        print(f"{law}: MSE {mse}; TV {np.abs(d).sum() / (r.t[-1] - r.t[0]):.3g} Nm/s; increment sign changes "
              f"{np.mean(d[1:] * d[:-1] < 0):.1%}; max |e| before the fault {np.abs(r.e[r.t < 5.0]).max():.2e} rad")


if __name__ == "__main__":
    main()

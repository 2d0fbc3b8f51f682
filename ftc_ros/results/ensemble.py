"""How well a run's MSE is defined: an ensemble of runs whose q(0) differs by a rounding error.

A law whose closed loop chatters chaotically (``aftc_stsmc`` at Ts = 1 ms, docs/reproduction.md)
gives a 20 s MSE that moves by per cents when the initial state moves by 1e-14 rad; printing one
run's MSE to four digits would claim a precision the number does not have. Each ensemble member
starts from q(0) + d, d ~ N(0, perturbation^2) per joint from a seeded generator, so the ensemble
is reproducible; the spread is shown where it exceeds the printed precision.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..params.record import value_in

PERTURBATION = 1e-14    # rad: the size of a rounding error of q(0)
PRINTED_PRECISION = 5e-4   # relative: half a unit in the 4th significant digit of "1.234e-09"
SEED = 2024


def perturbed_params(flat: dict[str, Any], runs: int, n: int, seed: int = SEED,
                     perturbation: float = PERTURBATION) -> list[dict[str, Any]]:
    """``runs`` copies of ``flat`` with ``initial_positions`` moved by seeded N(0, perturbation^2)."""
    q0 = np.asarray(value_in(flat, "initial_positions"), float)
    out = []
    for k in range(runs):
        d = np.random.default_rng([seed, k]).normal(0.0, perturbation, size=q0.shape)
        out.append({**flat, "initial_positions": (q0 + d).tolist()})
    return out


def spread(mses: list[dict[str, float]], seed: int = SEED, perturbation: float = PERTURBATION) -> dict[str, Any]:
    """Mean, standard deviation (ddof 1), min and max per joint of the members' MSE, and whether the
    spread exceeds the printed precision (``shown``)."""
    joints = list(mses[0])
    values = np.array([[m[j] for j in joints] for m in mses])
    mean = values.mean(axis=0)
    std = values.std(axis=0, ddof=1) if len(mses) > 1 else np.zeros(len(joints))
    rel = np.divide(std, np.abs(mean), out=np.zeros_like(std), where=mean != 0)
    as_dict = lambda a: dict(zip(joints, a.tolist()))  # noqa: E731
    return {"runs": len(mses), "seed": seed, "perturbation": perturbation, "mean": as_dict(mean),
            "std": as_dict(std), "min": as_dict(values.min(axis=0)), "max": as_dict(values.max(axis=0)),
            "max_relative_std": float(rel.max()), "shown": bool(rel.max() > PRINTED_PRECISION)}

"""The benchmark's statistics on paired draws: failure rates with Wilson intervals, per-draw ranks with
failures last and ties at mid-ranks, paired Wilcoxon signed-rank tests with Holm's correction, and
Friedman's test with Nemenyi's critical difference over scenarios (Demsar, JMLR 7, 2006).

Every law meets draw k of a scenario with the same values, so laws are compared on per-draw outcomes,
never on unpaired marginal intervals. A failed run (the protocol's criterion) is worse than every run
of its draw that did not fail; two failed runs of one draw tie. SciPy (the ``studies`` extra) gives
the tests' distributions.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import combinations

import numpy as np

Z95 = 1.959963984540054


def wilson(failures: int, n: int, z: float = Z95) -> tuple[float | None, float | None]:
    """Wilson's 95 % score interval of a rate ``failures / n`` (good at 0 and 1, where the normal one is not)."""
    if n <= 0:
        return None, None
    p = failures / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def outcome_matrix(values: dict[str, Sequence[float | None]], failed: dict[str, Sequence[bool]]) -> np.ndarray:
    """``(draws, laws)`` outcomes, lower better: the metric of a run that did not fail, +inf for a failure
    (and for a run with no finite metric: it cannot be placed above one that has it)."""
    laws = list(values)
    out = np.full((len(values[laws[0]]), len(laws)), np.inf)
    for j, law in enumerate(laws):
        for k, (v, f) in enumerate(zip(values[law], failed[law])):
            if not f and v is not None and math.isfinite(v):
                out[k, j] = v
    return out


def midranks(row: np.ndarray) -> np.ndarray:
    """Ranks 1..m of one draw's outcomes (lower is better), ties (two failures among them) at their mean rank."""
    order = np.argsort(row, kind="stable")
    ranks = np.empty(row.size)
    i = 0
    while i < row.size:
        j = i
        while j + 1 < row.size and (row[order[j + 1]] == row[order[i]]):
            j += 1
        ranks[order[i:j + 1]] = (i + j) / 2 + 1
        i = j + 1
    return ranks


def draw_ranks(outcomes: np.ndarray) -> np.ndarray:
    """Per draw, every law's mid-rank: ``(draws, laws)``."""
    return np.vstack([midranks(row) for row in outcomes]) if outcomes.size else outcomes


def _paired_differences(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a - b per draw, a failure on one side the largest difference of all (its sign kept), both: a tie."""
    with np.errstate(invalid="ignore"):   # inf - inf: both failed, a tie
        d = np.where(np.isinf(a) & np.isinf(b), 0.0, a - b)
    finite = d[np.isfinite(d)]
    top = 2.0 * (np.abs(finite).max() if finite.size else 1.0) + 1.0
    return np.where(np.isposinf(d), top, np.where(np.isneginf(d), -top, d))


EXACT_FLIPS_MAX_N = 13   # SciPy's own bound: up to 2**13 sign patterns its permutation test enumerates


def _sign_flip_p(d: np.ndarray) -> float:
    """The two-sided p of the signed-rank statistic over all 2**n sign flips of ``d`` (zeros dropped, ties
    at mid-ranks): the value SciPy's ``wilcoxon(d, zero_method="wilcox")`` gives for ``n <= 13`` with
    ties or zeros, by a permutation test that costs about 0.2 s a call; here one matrix product. The
    ranks are halves, so every sum is exact; the comparison keeps SciPy's tolerance (100 eps)."""
    from scipy.stats import rankdata  # the studies extra
    nonzero = d[d != 0]
    ranks = rankdata(np.abs(nonzero))
    observed = float(ranks[nonzero > 0].sum())
    patterns = (np.arange(2 ** nonzero.size)[:, None] >> np.arange(nonzero.size)) & 1
    null = patterns @ ranks
    gamma = abs(100 * np.finfo(float).eps * observed)
    below = np.count_nonzero(null <= observed + gamma) / null.size
    above = np.count_nonzero(null >= observed - gamma) / null.size
    return float(np.clip(2 * min(below, above), 0.0, 1.0))


def _has_ties_or_zeros(d: np.ndarray) -> bool:
    nonzero = np.abs(d[d != 0])
    return nonzero.size < d.size or np.unique(nonzero).size < nonzero.size


def wilcoxon_p(a: np.ndarray, b: np.ndarray) -> float:
    """The two-sided p of Wilcoxon's signed-rank test on the paired draws (1.0 when they never differ):
    SciPy's, with its exact permutation case (a few draws, ties or zeros) computed at once."""
    from scipy.stats import wilcoxon  # the studies extra
    d = _paired_differences(a, b)
    if not np.any(d != 0):
        return 1.0
    if d.size <= EXACT_FLIPS_MAX_N and _has_ties_or_zeros(d):
        return _sign_flip_p(d)
    return float(wilcoxon(d, zero_method="wilcox").pvalue)


def holm(pvalues: dict[tuple[str, str], float]) -> dict[tuple[str, str], float]:
    """Holm's step-down adjusted p-values (a family's error rate at most alpha)."""
    items = sorted(pvalues.items(), key=lambda kv: kv[1])
    m, running, out = len(items), 0.0, {}
    for i, (key, p) in enumerate(items):
        running = max(running, min(1.0, (m - i) * p))
        out[key] = running
    return out


def pairwise(outcomes: np.ndarray, laws: list[str], alpha: float = 0.05) -> list[dict]:
    """Every pair of laws on one scenario: Holm-adjusted Wilcoxon p, which is better by median per-draw
    rank, and ``indistinguishable`` when the adjusted p is not below ``alpha``."""
    ranks = draw_ranks(outcomes)
    raw = {(laws[i], laws[j]): wilcoxon_p(outcomes[:, i], outcomes[:, j]) for i, j in combinations(range(len(laws)), 2)}
    adjusted = holm(raw)
    rows = []
    for (a, b), p in adjusted.items():
        i, j = laws.index(a), laws.index(b)
        wins = int(np.sum(ranks[:, i] < ranks[:, j])), int(np.sum(ranks[:, j] < ranks[:, i]))
        better = None if p >= alpha else (a if wins[0] > wins[1] else b)
        rows.append({"a": a, "b": b, "p_holm": p, "wins_a": wins[0], "wins_b": wins[1], "better": better,
                     "indistinguishable": better is None})
    return sorted(rows, key=lambda r: (r["a"], r["b"]))


def nemenyi_cd(laws: int, blocks: int, alpha: float = 0.05) -> float:
    """Nemenyi's critical difference of mean ranks: q_alpha sqrt(k (k + 1) / (6 N)), q from the
    studentized range at infinite degrees of freedom over sqrt(2)."""
    from scipy.stats import studentized_range  # the studies extra
    q = float(studentized_range.ppf(1 - alpha, laws, 1e9)) / math.sqrt(2)
    return q * math.sqrt(laws * (laws + 1) / (6.0 * blocks))


def friedman(rank_table: np.ndarray) -> dict:
    """Friedman's test over ``(blocks, laws)`` ranks (a block: a scenario, its laws ranked by mean per-draw
    rank), with Iman and Davenport's F; the mean ranks and Nemenyi's critical difference."""
    from scipy.stats import f as f_dist  # the studies extra
    n, k = rank_table.shape
    mean = rank_table.mean(axis=0)
    chi2 = 12.0 * n / (k * (k + 1)) * (np.sum(mean**2) - k * (k + 1) ** 2 / 4.0)
    denominator = n * (k - 1) - chi2
    ff = (n - 1) * chi2 / denominator if denominator > 0 else math.inf
    p = float(f_dist.sf(ff, k - 1, (k - 1) * (n - 1))) if math.isfinite(ff) else 0.0
    return {"blocks": n, "laws": k, "chi2": float(chi2), "iman_davenport_f": float(ff), "p": p,
            "mean_ranks": [float(r) for r in mean], "critical_difference": nemenyi_cd(k, n)}

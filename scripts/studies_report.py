"""docs/studies.md's tables and figure from the two Monte Carlo tables of scripts/studies.

Usage: python scripts/studies_report.py studies/faults-paper/runs.csv studies/faults-tuned/runs.csv docs/
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ftc_ros.studies.runner import read_table

LAWS = ("ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc")


def by_law(rows):
    return {law: [r for r in rows if r["law"] == law and not r.get("error")] for law in LAWS}


def stats(rows) -> str:
    ok = np.array([r["mse_sum"] for r in rows if not r["diverged"] and np.isfinite(r["mse_sum"])])
    div = sum(bool(r["diverged"]) for r in rows)
    over = sum(bool(r.get("over_effort_limit")) for r in rows)
    if not ok.size:
        return f"| {len(rows)} | {div} | n/a | n/a | n/a | n/a | {over} |"
    return (f"| {len(rows)} | {div} | {ok.mean():.2e} | {np.median(ok):.2e} | {np.percentile(ok, 95):.2e} | "
            f"{ok.max():.2e} | {over} |")


def wins(groups) -> dict[str, float]:
    """How often each law has the smallest MSE sum on the same draw (index k), diverged = worst."""
    ks = sorted({r["k"] for rows in groups.values() for r in rows})
    table = {law: {r["k"]: (np.inf if r["diverged"] else r["mse_sum"]) for r in rows} for law, rows in groups.items()}
    count = dict.fromkeys(groups, 0)
    for k in ks:
        best = min(groups, key=lambda law: table[law].get(k, np.inf))
        count[best] += 1
    return {law: c / len(ks) for law, c in count.items()}


def main(paper_csv: str, tuned_csv: str, out_dir: str) -> None:
    paper, tuned = by_law(read_table(Path(paper_csv))), by_law(read_table(Path(tuned_csv)))
    print("| law | gains | runs | diverged | MSE sum: mean | median | 95th pct | worst | over the URDF effort limit |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for law in LAWS:
        print(f"| {law} | paper {stats(paper[law])}")
        print(f"| {law} | tuned {stats(tuned[law])}")
    wp, wt = wins(paper), wins(tuned)
    print("\n| law | best on the same draw, paper gains | tuned gains |\n| --- | --- | --- |")
    for law in LAWS:
        print(f"| {law} | {wp[law]:.0%} | {wt[law]:.0%} |")
    both = {**{f"{law} paper": paper[law] for law in LAWS}, **{f"{law} tuned": tuned[law] for law in LAWS}}
    print("\nBest of all eight law-and-gains pairs on the same draw:",
          ", ".join(f"{k} {v:.0%}" for k, v in sorted(wins(both).items(), key=lambda kv: -kv[1]) if v))
    value = lambda r: np.inf if r["diverged"] else r["mse_sum"]  # noqa: E731
    p_aftc = {r["k"]: value(r) for r in paper["aftc_stsmc"]}
    t_nn = [value(r) < p_aftc[r["k"]] for r in tuned["nn_stsmc"] if r["k"] in p_aftc]
    print(f"Tuned nn_stsmc beats aftc_stsmc at the paper's gains on {np.mean(t_nn):.0%} of the draws.")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    data, labels = [], []
    for law in LAWS:
        for name, groups in (("paper", paper), ("tuned", tuned)):
            v = [r["mse_sum"] for r in groups[law] if not r["diverged"] and r["mse_sum"] > 0]
            data.append(v)
            labels.append(f"{law}\n{name}")
    ax.boxplot(data, tick_labels=labels, whis=(5, 95))
    ax.set_yscale("log")
    ax.set_ylabel("MSE summed over joints [rad^2]")
    ax.set_title(f"{len(paper['ftsmc'])} fault draws per law (config/studies/faults.yaml); whiskers 5-95 %")
    ax.grid(alpha=0.3, which="both", lw=0.4)
    ax.tick_params(axis="x", labelsize=7)
    fig.tight_layout()
    fig.savefig(Path(out_dir) / "studies_mc.png", dpi=200)


if __name__ == "__main__":
    main(*sys.argv[1:4])

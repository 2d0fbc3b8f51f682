"""docs/benchmark.md's sentences about the published runs, written from docs/benchmark-v3/benchmark.json
(which ``./scripts/benchmark-page`` makes from the results file), so that the page's prose and its
numbers have one source. Two blocks of docs/benchmark.md are generated, each between
``<!-- generated: NAME -->`` and ``<!-- end: NAME -->``: ``holds`` (how many runs, the n reached, the
paired tests) and ``views`` (printed against tuned gains, the mean ranks, Friedman's test, what is not
done). The rest of the page is written by hand.

    python scripts/benchmark_prose.py          # rewrite the blocks
    python scripts/benchmark_prose.py --check  # exit 1 when they are stale
"""

from __future__ import annotations

import json
import re
import sys
import textwrap
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "benchmark.md"
RESULTS = ROOT / "docs" / "benchmark-v3" / "benchmark.json"
PROTOCOL = ROOT / "benchmark" / "suite-v3" / "protocol.yaml"
RUNS_PER_S = 1.2   # the benchmark's pace on this repository's 2-core machine, two processes (docs/benchmark.md)
NAMES = {"super_twisting": "super-twisting", "computed_torque": "computed torque"}


def _name(law: str) -> str:
    return NAMES.get(law, f"`{law}`")


def _failures(result: dict) -> dict[str, tuple[int, int]]:
    """Per entry: (failed runs, runs that ran) over every scenario."""
    out: dict[str, tuple[int, int]] = {}
    for c in result["cells"]:
        m = c["metrics"]
        failed, ran = out.get(c["law"], (0, 0))
        out[c["law"]] = (failed + m["failures"]["count"], ran + m["n"] - m["refused"])
    return out


def holds(result: dict, wanted: int) -> str:
    """The runs the file holds, the n reached against the protocol's, and what the paired tests separate."""
    cells, pairs = result["cells"], [p for s in result["ranking"]["per_scenario"].values() for p in s["pairs"]]
    runs, draws = sum(c["n"] for c in cells), min(c["n"] for c in cells)
    printed = sum(c["n"] for c in cells if not c["law"].endswith("@tuned"))
    separated = sum(not p["indistinguishable"] for p in pairs)
    sizes = sorted({len(s["pairs"]) for s in result["ranking"]["per_scenario"].values()}, reverse=True)
    most = sizes[0]
    entries = len({c["law"] for c in cells})
    laws = len({c["law"] for c in cells if not c["law"].endswith("@tuned")})
    fewer = f", {', '.join(map(str, sizes[1:]))} where `pftc_stsmc_bl` is refused" if len(sizes) > 1 else ""
    reached = (f"The protocol asks for {wanted} per cell, and every cell has them." if draws >= wanted else
               f"The protocol asks for {wanted} per cell: the file is at {draws}.")
    return (f"Runs are resumable across sessions, and the file is committed as it grows. As published now: all "
            f"{runs:,} runs of n = {draws} draws per cell: every one of the {len(result['scenarios'])} scenarios and "
            f"the {laws} built-in laws at their printed gains ({printed:,} rows; `pftc_stsmc_bl` is refused on the "
            "UR5 and the Panda: no gains of their joint count, see `config/`), and the same draws of every law at its "
            f"tuned set, `LAW@tuned` ({runs - printed:,} rows, on all three robots). {reached} The paired tests per "
            f"scenario (Wilcoxon signed-rank, Holm's correction over the scenario's {most} pairs of {entries} "
            f"entries{fewer}) separate {separated:,} of the {len(pairs):,} pairs at n = {draws}; at "
            "n = 10 they could separate none: the smallest exact p of 10 draws, 2/2^10 = 0.002, "
            f"times {most} is {2 / 2 ** 10 * most:.2f}. "
            "The Friedman tests over the scenarios below separate at every n the file has had.")


def views(result: dict, wanted: int) -> str:
    """Printed against tuned gains (scores over the common scenarios, failures), the mean ranks of the base
    laws at either gains with the critical difference, Friedman's test, and what is not done yet."""
    scores, fails = result["scores"]["laws"], _failures(result)

    def common(law: str) -> str:
        return f"{scores[law]['score_common']:+.3f}"

    def moved(law: str) -> str:
        return f"from {common(law)} to {common(law + '@tuned')}"

    def failed(law: str) -> str:
        return "{} of {}".format(*fails[law])
    printed = [(m["law"], m["mean_rank"]) for m in result["ranking"]["overall"]["mean_ranks"]]
    tuned = result["ranking"]["overall_tuned"]
    ranks = [(m["law"].removesuffix("@tuned"), m["mean_rank"]) for m in tuned["mean_ranks"]]
    cd = tuned["critical_difference"]
    near = [f"{_name(law)} ({r:.2f})" for law, r in ranks[1:] if r - ranks[0][1] < cd]
    near_text = (", ".join(near[:-1]) + " and " + near[-1]) if len(near) > 1 else "".join(near)
    draws = min(c["n"] for c in result["cells"])
    goal = wanted if draws < wanted else 50   # the issue: 30 per cell at least, 50 where the time allows
    left = sum(c["n"] for c in result["cells"]) * (goal - draws) // draws
    target = f"n = {goal} per cell" + (", which the issue asks for where the time allows" if goal > wanted else "")
    other = _failures({"cells": [c for c in result["cells"] if c["scenario"] in ("ur5", "panda")]})
    friedman = tuned["friedman"]
    pd = "{} of {}".format(*other["pd_gravity"])
    tuning = (
        "and the overall table's **score over the scenarios every entry ran** (20: the printed `pftc_stsmc_bl` is "
        "refused on the UR5 and the Panda) puts a tuned entry beside its printed law like with like; a law's own "
        "score is over every scenario it ran. Read from the page: tuning helps the laws whose printed gains were "
        f"made for another plant most. `ftsmc` fails {failed('ftsmc@tuned')} runs tuned against {failed('ftsmc')} "
        f"printed, and its score over the common scenarios goes {moved('ftsmc')}; `nn_stsmc` {moved('nn_stsmc')}, "
        f"`pftc_stsmc` {moved('pftc_stsmc')}, `computed_torque` from 0 to {common('computed_torque@tuned')}, "
        f"`pd_gravity` {moved('pd_gravity')} (of its UR5 and Panda runs it fails {pd} at its TX60L gains, "
        f"{other['pd_gravity@tuned'][0]} tuned), `aftc_stsmc` {moved('aftc_stsmc')}.")
    first, second, last = printed[0], printed[1], printed[-1]
    order = (
        f"By mean rank among the base laws, at printed gains {_name(first[0])} ({first[1]:.2f}) and "
        f"{_name(second[0])} ({second[1]:.2f}) lead and {_name(last[0])} is last ({last[1]:.2f}); tuned, "
        f"{_name(ranks[0][0])} leads ({ranks[0][1]:.2f}) and {_name(ranks[-1][0])} is last ({ranks[-1][1]:.2f}), "
        f"with {near_text} within one critical difference ({cd:.2f}) of it. `ndob_ct`'s score over the common "
        f"scenarios is {common('ndob_ct')} printed and {common('ndob_ct@tuned')} tuned: the objective is the MSE, "
        "the score weighs peak error, RMS torque and total variation too. Friedman's test over the "
        f"{tuned['blocks']} scenarios: chi2 = {friedman['statistic']:.2f}, p = {friedman['p']:.2g}.")
    todo = (f"What is not done yet: {target} (the file is at n = {draws}; `--draws {goal}` resumes: {left:,} more "
            f"runs, about {left / RUNS_PER_S / 3600:.1f} h on the two cores here); a budget above the issue's "
            "minimum of 40 trials.")
    return f"{tuning} {order}\n\n{todo}"


def _wrap(text: str) -> str:
    return "\n\n".join("\n".join(textwrap.wrap(p, 100, break_on_hyphens=False, break_long_words=False))
                       for p in text.split("\n\n"))


def render(page: str, result: dict, wanted: int) -> str:
    """``page`` with its generated blocks written from ``result``."""
    for name, make in (("holds", holds), ("views", views)):
        block = re.compile(rf"(<!-- generated: {name} -->\n).*?(\n<!-- end: {name} -->)", re.S)
        if not block.search(page):
            raise SystemExit(f"{PAGE}: no block '{name}' (<!-- generated: {name} --> ... <!-- end: {name} -->)")
        text = _wrap(make(result, wanted))
        page = block.sub(lambda m, text=text: m.group(1) + text + m.group(2), page)
    return page


def wanted_draws() -> int:
    """The draws per cell the suite's protocol asks for."""
    return int(yaml.safe_load(PROTOCOL.read_text())["draws"])


def main(argv: list[str]) -> int:
    page = PAGE.read_text()
    want = render(page, json.loads(RESULTS.read_text()), wanted_draws())
    if "--check" in argv:
        if want != page:
            print(f"{PAGE} is stale: run python scripts/benchmark_prose.py", file=sys.stderr)
            return 1
        return 0
    PAGE.write_text(want)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

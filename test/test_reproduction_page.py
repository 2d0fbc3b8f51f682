"""docs/reproduction.md is generated (scripts/reproduction_page.py): the page equals its template rendered
with the stored results, and the stored results are what the code gives today (two deterministic runs
recomputed; the rest would take minutes: ``python scripts/reproduction_page.py --run``)."""

from __future__ import annotations

import importlib.util
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def page_module():
    spec = importlib.util.spec_from_file_location("reproduction_page", ROOT / "scripts" / "reproduction_page.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_page_is_its_template_rendered_with_the_stored_results():
    page = page_module()
    res = json.loads(page.RESULTS.read_text())
    want = page.render(page.TEMPLATE.read_text(), {**res, "derived": page.derived(res)})
    assert page.PAGE.read_text() == want, "docs/reproduction.md is stale: run python scripts/reproduction_page.py"
    assert "{{" not in want


def test_the_template_types_no_result_a_placeholder_should_give():
    """Outside the commands and parameters it names, the template's prose holds no measured number in
    scientific notation: those come from the results."""
    page = page_module()
    prose = "\n".join(line for line in page.TEMPLATE.read_text().splitlines() if not line.startswith(("-", "`")))
    prose = re.sub(r"\{\{[^}]*\}\}|`[^`]*`", "", prose)
    assert re.findall(r"\d\.\d+e-?\d+", prose) == []


@pytest.mark.parametrize("law", ["ftsmc", "pftc_stsmc"])
def test_the_stored_results_are_what_the_code_gives(law):
    from ftc_ros.run.scenario import Scenario
    from ftc_ros.run.simulator import simulate
    page = page_module()
    stored = json.loads(page.RESULTS.read_text())["single"][law]["mse"]
    fresh = simulate(Scenario.paper(law)).metrics()["mse"]
    # Within 0.2 %, not bit for bit: the laws' matrix products go through the BLAS numpy was built with, whose
    # kernels (and so the last bits) differ between CPUs, and PFTC's relay amplifies them. At one commit, FTSMC
    # gave the stored MSEs exactly on an AMD EPYC and PFTC S-TSMC within 8.7e-4 of them (the CI machine: at 4
    # digits); a change of the code moves them further.
    assert fresh == pytest.approx(stored, rel=2e-3), \
        "the code changed the numbers: python scripts/reproduction_page.py --run"


def test_the_readmes_summary_quotes_the_stored_results():
    page = page_module()
    res = json.loads(page.RESULTS.read_text())
    readme = " ".join((ROOT / "README.md").read_text().split())   # its line breaks do not matter
    for words in page.readme_figures(res).values():
        assert words in readme, f"README.md should say {words!r} (from docs/reproduction.json)"


def test_the_benchmark_page_was_made_from_the_published_results_file():
    """docs/benchmark-v3/ (./scripts/benchmark-page) names the digest of the results file it was made
    from, which must be the published one; docs/benchmark.md's count of runs and draws is the file's."""
    import csv
    import gzip
    import hashlib
    published = ROOT / "benchmark" / "suite-v3" / "results.csv.gz"
    digest = hashlib.sha256(published.read_bytes()).hexdigest()
    page = (ROOT / "docs" / "benchmark-v3" / "leaderboard.md").read_text()
    assert f"sha256 `{digest}`" in page, "docs/benchmark-v3 is stale: run ./scripts/benchmark-page"
    with gzip.open(published, "rt") as f:
        rows = list(csv.DictReader(f))
    cells: dict = {}
    for r in rows:
        cells.setdefault((r["law"], r["scenario"]), set()).add(r["k"])
    draws = min(len(k) for k in cells.values())
    prose = " ".join((ROOT / "docs" / "benchmark.md").read_text().split())
    assert f"{len(rows):,} runs of n = {draws} draws per cell" in prose


def test_docs_benchmark_md_says_what_the_published_results_say():
    """docs/benchmark.md's sentences about the runs (its generated blocks: the runs held, the n reached,
    the pairs separated; printed against tuned, the mean ranks, Friedman) are written from
    docs/benchmark-v3/benchmark.json by scripts/benchmark_prose.py: stale prose fails here."""
    spec = importlib.util.spec_from_file_location("benchmark_prose", ROOT / "scripts" / "benchmark_prose.py")
    prose = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(prose)
    page = prose.PAGE.read_text()
    result = json.loads(prose.RESULTS.read_text())
    stale = "docs/benchmark.md is stale: run ./scripts/benchmark-page"
    assert prose.render(page, result, prose.wanted_draws()) == page, stale
    assert "<!-- generated: views -->" in page and "<!-- generated: holds -->" in page

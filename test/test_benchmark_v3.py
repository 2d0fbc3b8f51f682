"""suite-v3: the frozen protocol, the failure criterion, the paired statistics, the absolute score and
``benchmark compare`` (a law run alone against published rows; two protocols never mixed)."""

import math

import numpy as np
import pytest

from ftc_ros.arm.resources import share_dir
from ftc_ros.laws import LAWS
from ftc_ros.studies.benchmark import BenchmarkError, _cd_groups, cell, compare, leaderboard, load_suite, ranking
from ftc_ros.studies.protocol import Failure, ProtocolError, load_protocol
from ftc_ros.studies.runner import write_table
from ftc_ros.studies.score import draw_ratio, overall_scores
from ftc_ros.studies.stats import (
    _paired_differences,
    draw_ranks,
    holm,
    midranks,
    nemenyi_cd,
    outcome_matrix,
    wilcoxon_p,
    wilson,
)

V3 = share_dir() / "benchmark" / "suite-v3"


def test_the_packaged_protocol_pins_what_a_result_depends_on():
    p = load_protocol(V3)
    assert p.suite == "suite-v3" and p.plant == {"engine": "pinocchio", "control_period": 0.001,
                                                 "integration_step": 0.0001, "duration": 10.0}
    assert p.limits[""] == [126.0, 47.0, 32.0] and len(p.limits["ur5"]) == 6
    p.check_robot("")   # the packaged URDF is the pinned one
    assert load_protocol(share_dir() / "benchmark" / "suite-v2") is None   # v1 and v2 stay as they ran
    gains = {"k": [1.0]}
    assert p.run_id("s", "ftsmc", 0, {"x": 1}, gains) != p.run_id("s", "ftsmc", 0, {"x": 1}, {"k": [2.0]})


def test_a_protocol_refuses_a_changed_urdf_and_a_pinned_setting_overridden(tmp_path):
    (tmp_path / "protocol.yaml").write_text((V3 / "protocol.yaml").read_text().replace(
        "6810abc0361b22f2", "0000000000000000"))
    (tmp_path / "01_paper.yaml").write_text((V3 / "01_paper.yaml").read_text())
    with pytest.raises(ProtocolError, match="the protocol pins"):
        load_suite(tmp_path, 2, None)
    with pytest.raises(BenchmarkError, match="pins the duration and the engine"):
        load_suite(V3, 2, 3.0)


def test_the_failure_criterion_is_the_errors_stretch_the_brake_or_a_non_finite_state():
    f = Failure(0.1, 0.5)
    t = np.arange(0, 2.0, 0.001)
    e = np.zeros((t.size, 2))
    assert f.failed(t, e, braked=False) == (False, "")
    e[500:900, 0] = 0.2    # 0.4 s above: not yet
    assert not f.failed(t, e, braked=False)[0]
    e[500:1100, 0] = 0.2   # 0.6 s above
    assert f.failed(t, e, braked=False)[0]
    assert f.failed(t, np.zeros((t.size, 2)), braked=True) == (True, "the safety brake held the arm")
    e[3, 1] = math.nan
    assert f.failed(t, e, braked=False) == (True, "a non-finite state")


def test_wilson_holds_at_zero_and_one_and_midranks_tie_failures():
    lo, hi = wilson(0, 30)
    assert lo == 0.0 and 0.10 < hi < 0.12          # the rule of three's neighbourhood
    assert wilson(30, 30)[1] == pytest.approx(1.0) and wilson(0, 0) == (None, None)
    assert midranks(np.array([3.0, np.inf, 1.0, np.inf])).tolist() == [2.0, 3.5, 1.0, 3.5]
    out = outcome_matrix({"a": [1.0, 5.0], "b": [2.0, 1.0]}, {"a": [False, True], "b": [False, False]})
    assert draw_ranks(out).tolist() == [[1.0, 2.0], [2.0, 1.0]]   # a's failure ranks below b's survivor


def test_holm_and_the_critical_difference_match_their_references():
    adjusted = holm({("a", "b"): 0.01, ("a", "c"): 0.04, ("b", "c"): 0.03})
    assert adjusted == {("a", "b"): 0.03, ("b", "c"): 0.06, ("a", "c"): 0.06}
    # Demsar (2006), Table 5: q_0.05 = 3.164 for k = 10; CD = q sqrt(k (k + 1) / (6 N)), N = 14
    assert nemenyi_cd(10, 14) == pytest.approx(3.164 * math.sqrt(110 / 84), abs=2e-3)


def test_the_cd_diagrams_bars_join_the_maximal_groups_within_the_critical_difference():
    assert _cd_groups([1.0, 2.0, 5.0, 6.0], 1.5) == [(0, 1), (2, 3)]
    assert _cd_groups([1.0, 1.5, 2.0], 1.2) == [(0, 2)]          # (1, 2) lies inside (0, 2): no bar
    assert _cd_groups([1.0, 2.0, 3.0], 1.5) == [(0, 1), (1, 2)]  # overlapping groups, each its bar
    assert _cd_groups([1.0, 4.0], 2.0) == []                     # separated: no bar


def test_the_exact_sign_flip_p_is_scipys_bit_for_bit_with_ties_and_zeros():
    from scipy.stats import wilcoxon
    rng = np.random.default_rng(7)
    cases = [rng.choice([-2.0, -1.0, 0.0, 0.5, 1.0, 2.0], size=int(rng.integers(2, 14))) for _ in range(10)]
    cases += [np.array([np.inf, 1.0, 1.0, -0.5, 0.0])]   # a failure on one side, ties, a zero
    for a in cases:
        d = _paired_differences(a, np.zeros_like(a))
        if np.any(d != 0):
            assert wilcoxon_p(a, np.zeros_like(a)) == float(wilcoxon(d, zero_method="wilcox").pvalue), d


def test_the_score_is_absolute_adding_a_law_changes_no_other_score():
    def rows(law, mses, failed=()):
        return [{"law": law, "scenario": "s", "k": k, "mse": m, "failed": k in failed, "refused": False}
                for k, m in enumerate(mses)]
    scoring = {"reference_law": "ref", "metrics": {"mse": 1.0}, "cap": 2.0}
    base = rows("ref", [1e-4, 1e-4, 1e-4]) + rows("a", [1e-5, 1e-5, 1e-3], failed={2})
    one = overall_scores(base, scoring)["laws"]
    two = overall_scores(base + rows("b", [1e-6, 1e-6, 1e-6]), scoring)["laws"]
    assert one["a"] == two["a"] and one["ref"]["score"] == 0.0
    assert one["a"]["score"] == pytest.approx((-1 - 1 + 2) / 3)   # a failure counts +cap
    assert draw_ratio(None, True, 1.0, True, 2.0) == 0.0 and draw_ratio(1.0, False, None, True, 2.0) == -2.0


def test_an_entry_scored_on_fewer_scenarios_is_compared_on_the_common_ones_too():
    """A law refused on a scenario (no tuned set for its robot) has its own mean over fewer scenarios; the score
    over the scenarios every entry ran puts it beside the others like with like."""
    scoring = {"reference_law": "ref", "metrics": {"mse": 1.0}, "cap": 2.0}
    rows = (_rows("ref", [1e-4] * 2) + _rows("a", [1e-4] * 2) + _rows("ref", [1e-4] * 2, scenario="t")
            + _rows("a", [1e-6] * 2, scenario="t") + _rows("b", [1e-5] * 2))
    out = overall_scores(rows, scoring)
    a, b = out["laws"]["a"], out["laws"]["b"]
    assert out["common_scenarios"] == ["s"] and (a["scenarios"], b["scenarios"]) == (2, 1)
    assert a["score"] == pytest.approx(-1.0) and a["score_common"] == pytest.approx(0.0)
    assert b["score"] == b["score_common"] == pytest.approx(-1.0)


def _rows(law, mses, failed=(), scenario="s"):
    return [{"id": f"{law}-{scenario}-{k}", "law": law, "scenario": scenario, "k": k, "mse": m,
             "failed": k in failed, "diverged": False, "refused": False, "settling_s": None, "peak_after": 0.1}
            for k, m in enumerate(mses)]


def test_a_cell_counts_every_draw_and_labels_survivor_metrics():
    c = cell(_rows("a", [1.0, 2.0, 3.0, 4.0], failed={3}))
    assert c["n"] == 4 and c["failures"]["count"] == 1 and c["failures"]["rate"] == 0.25
    assert c["mse"]["n"] == 3 and c["mse"]["over"] == "survivors" and c["mse"]["mean"] == 2.0
    assert c["not_settled"] == 3   # censored: counted, not dropped


def test_the_ranking_is_paired_and_variants_take_no_rank_slot():
    rows = []
    for s in ("s1", "s2", "s3"):
        rows += _rows("ftsmc", [1.0] * 8, scenario=s) + _rows("nn_stsmc", [0.5] * 8, scenario=s)
        rows += _rows("nn_stsmc_robust", [0.5] * 8, scenario=s) + _rows("pd_gravity", [2.0] * 8, failed={0}, scenario=s)
    r = ranking(rows, ["s1", "s2", "s3"], ["ftsmc", "nn_stsmc", "nn_stsmc_robust", "pd_gravity"])
    order = [o["law"] for o in r["per_scenario"]["s1"]["order"]]
    assert order[-1] == "pd_gravity" and r["overall"]["laws"] == ["ftsmc", "nn_stsmc", "pd_gravity"]
    pair = next(p for p in r["per_scenario"]["s1"]["pairs"] if {p["a"], p["b"]} == {"nn_stsmc", "nn_stsmc_robust"})
    assert pair["indistinguishable"]
    assert {"statistic", "p"} <= set(r["overall"]["friedman"]) and r["overall"]["critical_difference"] > 0


def test_the_page_counts_the_pairs_each_scenario_separates_and_over_all():
    """8 draws where pd_gravity is worse than ftsmc by a different amount each draw, and ftsmc ties its
    copy nn_stsmc: Holm over the three pairs separates two (exact p 2/2^8 each), the tie none."""
    from ftc_ros.studies.benchmark import leaderboard_markdown
    worse = [2.0 + 0.1 * k for k in range(8)]
    rows = _rows("ftsmc", [1.0] * 8) + _rows("nn_stsmc", [1.0] * 8) + _rows("pd_gravity", worse)
    result = leaderboard(rows, [{"name": "s", "scored": [0]}], ["ftsmc", "nn_stsmc", "pd_gravity"], "mine")
    text = " ".join(leaderboard_markdown(result, "cmd").split())
    assert "Paired over 8 draws (Wilcoxon signed-rank, Holm-corrected, 5 %): 2 of 3 pairs separated; " \
           "indistinguishable: `ftsmc` ~ `nn_stsmc`." in text
    assert "within each of the 1 scenarios, 5 %): 2 of 3 pairs separated." in text


def test_rows_written_before_the_gains_column_read_with_their_entrys_gains(tmp_path):
    from ftc_ros.studies.benchmark import read_results
    rows = _rows("ftsmc", [1.0]) + _rows("ftsmc@tuned", [0.5]) + [{**_rows("pd_gravity", [2.0])[0], "gains": "printed"}]
    for r in rows:
        r["protocol"] = "p1"
    write_table(tmp_path / "old.csv", rows)   # the first rows lack the column: empty when read
    assert [r["gains"] for r in read_results(tmp_path / "old.csv")] == ["printed", "tuned", "printed"]


def test_compare_builds_the_leaderboard_of_results_files_and_refuses_two_protocols(tmp_path):
    a, b = _rows("ftsmc", [1.0] * 4), _rows("nn_stsmc", [0.5] * 4)
    for r in a + b:
        r["protocol"], r["suite"] = "p1", "mine"
    write_table(tmp_path / "a.csv", a)
    write_table(tmp_path / "b.csv", b)
    result = compare([tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "a.csv"])   # a row counts once
    assert [c["n"] for c in result["cells"]] == [4, 4]
    from ftc_ros.studies.benchmark import leaderboard_markdown
    assert "(n = 4)" in leaderboard_markdown(result, "cmd")   # an interval from 4 runs says so
    assert result["cells"] == leaderboard(result["runs"], result["scenarios"], ["ftsmc", "nn_stsmc"], "mine")["cells"]
    other = [{**r, "protocol": "p2"} for r in b]
    write_table(tmp_path / "c.csv", other)
    with pytest.raises(BenchmarkError, match="2 protocols"):
        compare([tmp_path / "a.csv", tmp_path / "c.csv"])


def test_a_law_without_gains_for_the_robot_has_an_id_and_is_refused():
    from ftc_ros.studies.protocol import effective_gains
    assert "refused" in effective_gains("pftc_stsmc_bl", {}, 6)   # 3-joint defaults on a 6-joint arm
    assert "refused" not in effective_gains("pftc_stsmc_bl", {}, 3)


def _tuned_suite(tmp_path, kp_scale: float = 2.0):
    """suite-v3's protocol and two of its scenarios (the TX60L's and the UR5's) with a tuned set of
    computed_torque for the TX60L only."""
    import yaml

    from ftc_ros.studies.tuning import gains_file
    suite = tmp_path / "suite"
    suite.mkdir()
    for name in ("protocol.yaml", "01_paper.yaml", "10_ur5.yaml"):
        (suite / name).write_text((V3 / name).read_text())
    kp = yaml.safe_load((share_dir() / "config" / "paper.yaml").read_text())["/**"]["ros__parameters"].get(
        "computed_torque", {}).get("kp", [400.0] * 3)
    gains = {"computed_torque.kp": [kp_scale * float(v) for v in kp]}
    (suite / "tuned" / "tx60l").mkdir(parents=True)
    (suite / "tuned" / "tx60l" / "computed_torque.yaml").write_text(
        gains_file("computed_torque", gains, "Tuned by: a test\nOptuna study 's' in a.db: best of 40 trials, "
                                                          "trial 7, objective 1.5e-05 (mean MSE sum)\n"
                                                          "At a search bound: computed_torque.kd (high)"))
    return suite


def test_a_tuned_entry_runs_the_suites_set_beside_the_printed_one_and_is_refused_where_there_is_none(tmp_path):
    """``LAW@tuned``: the same draws at the suite's tuned gains (its own ids and gains digests, ``gains:
    tuned``), refused with the reason on a robot without a set; ranked overall among tuned entries apart."""
    from ftc_ros.cli.benchmark import entries
    from ftc_ros.studies.benchmark import leaderboard_markdown, run_benchmark
    suite_dir = _tuned_suite(tmp_path)
    laws = entries(suite_dir, ["computed_torque", "pd_gravity"], "both", True)
    assert laws == ["computed_torque", "computed_torque@tuned", "pd_gravity"]   # a tuned set exists for one
    assert entries(suite_dir, ["pd_gravity"], "tuned", True) == ["pd_gravity@tuned"]
    every = entries(suite_dir, ["all"], "both", True)   # the default: every registered law, tuned where a set is
    assert every[:2] == ["ftsmc", "aftc_stsmc"] and len(every) == len(LAWS) + 1 and "computed_torque@tuned" in every
    with pytest.raises(ValueError, match="a suite with a protocol"):
        entries(suite_dir, ["computed_torque"], "both", False)
    suite = load_suite(suite_dir, 2, None)
    for s in suite:   # short runs: what is checked is which gains ran, not how well
        s.base["duration"] = 0.2
    result = run_benchmark(suite, laws, jobs=1, table=tmp_path / "runs.csv")
    rows = {(r["scenario"], r["law"], r["k"]): r for r in result["runs"]}
    printed, tuned = rows[("paper", "computed_torque", 0)], rows[("paper", "computed_torque@tuned", 0)]
    assert (printed["gains"], tuned["gains"]) == ("printed", "tuned")
    assert printed["id"] != tuned["id"] and printed["gains_digest"] != tuned["gains_digest"]
    assert printed["mse"] != tuned["mse"] and printed["p.fault.onset"] == tuned["p.fault.onset"]   # paired draws
    ur5 = rows[("ur5", "computed_torque@tuned", 1)]
    assert ur5["refused"] is True and "no tuned gains of computed_torque for ur5" in ur5["error"]
    assert rows[("ur5", "computed_torque", 1)]["refused"] is False
    cells = {(c["scenario"], c["law"]): c for c in result["cells"]}
    assert cells[("ur5", "computed_torque@tuned")]["n"] == 2 == cells[("ur5", "computed_torque@tuned")]["metrics"][
        "refused"]
    assert result["ranking"]["overall"]["laws"] == ["computed_torque", "pd_gravity"]
    assert result["ranking"]["overall_tuned"]["laws"] == ["computed_torque@tuned"]
    assert result["tuned_sets"] == [{"robot": "tx60l", "law": "computed_torque",
                                     "file": "tuned/tx60l/computed_torque.yaml",
                                     "at_bound": ["computed_torque.kd (high)"], "trials": 40, "best_trial": 7,
                                     "objective": 1.5e-05}]
    text = leaderboard_markdown(result, "cmd")
    assert "| `computed_torque@tuned` |  | tuned |" in text
    assert "| 40 | 7 | 1.5e-05 | `computed_torque.kd (high)` |" in text
    again = run_benchmark(load_suite(suite_dir, 2, None), laws, jobs=1, table=tmp_path / "runs.csv")
    assert len(again["runs"]) == len(result["runs"])   # resumed: every row, refused ones too, found by its id


def test_a_tuned_set_that_appears_replaces_the_refusals_in_the_table(tmp_path):
    """The UR5's refused ``computed_torque@tuned`` rows in a results table: once a set for the UR5 exists, a
    resumed run replaces them by runs, and a set tuned again replaces those; the table never holds a draw
    twice, and compare refuses files that do."""
    from ftc_ros.studies.benchmark import run_benchmark
    from ftc_ros.studies.runner import read_table
    from ftc_ros.studies.tuning import gains_file
    suite_dir, table = _tuned_suite(tmp_path), tmp_path / "runs.csv"

    def run():
        suite = load_suite(suite_dir, 2, None)
        for s in suite:
            s.base["duration"] = 0.2
        run_benchmark(suite, ["computed_torque@tuned"], jobs=1, table=table)
        return [r for r in read_table(table) if r["scenario"] == "ur5"]
    assert [r["refused"] for r in run()] == [True, True]
    (suite_dir / "tuned" / "ur5").mkdir()
    (suite_dir / "tuned" / "ur5" / "computed_torque.yaml").write_text(gains_file(
        "computed_torque", {"computed_torque.kp": [300.0] * 6, "computed_torque.kd": [30.0] * 6}, "Tuned by: a test"))
    after = run()
    assert sorted((r["k"], r["refused"]) for r in after) == [(0, False), (1, False)]
    first = tmp_path / "first.csv"
    first.write_text(table.read_text())
    (suite_dir / "tuned" / "ur5" / "computed_torque.yaml").write_text(gains_file(   # the set tuned again
        "computed_torque", {"computed_torque.kp": [200.0] * 6, "computed_torque.kd": [20.0] * 6}, "Tuned by: a test"))
    again = run()
    assert sorted(r["k"] for r in again) == [0, 1] and {r["id"] for r in again}.isdisjoint({r["id"] for r in after})
    with pytest.raises(BenchmarkError, match="two runs of computed_torque@tuned on ur5, draw 0"):
        compare([str(first), str(table)])   # the old set's rows beside the new ones: a draw twice


def test_a_tuned_set_equal_to_the_printed_gains_still_gives_its_entry_every_draw(tmp_path):
    """The best of a study can be its trial 0, the printed gains (the UR5's aftc_stsmc): the two entries
    are then the same run under one id, and each keeps its rows in the table and its cell (n = draws)."""
    from ftc_ros.studies.benchmark import run_benchmark
    from ftc_ros.studies.protocol import effective_gains
    from ftc_ros.studies.runner import read_table
    from ftc_ros.studies.tuning import gains_file
    suite_dir, table = _tuned_suite(tmp_path), tmp_path / "runs.csv"
    paper = next(s for s in load_suite(suite_dir, 2, None) if s.name == "paper")
    printed = effective_gains("computed_torque", paper.base, 3)
    (suite_dir / "tuned" / "tx60l" / "computed_torque.yaml").write_text(gains_file(
        "computed_torque", {f"computed_torque.{k}": v for k, v in printed.items()}, "Tuned by: a test"))
    suite = [s for s in load_suite(suite_dir, 2, None) if s.name == "paper"]
    suite[0].base["duration"] = 0.2
    run_benchmark(suite, ["computed_torque"], jobs=1, table=table)   # the printed rows first, then both entries
    result = run_benchmark(suite, ["computed_torque", "computed_torque@tuned"], jobs=1, table=table)
    rows = {(r["law"], r["k"]): r for r in read_table(table)}
    assert len(rows) == 4 and rows[("computed_torque", 0)]["id"] == rows[("computed_torque@tuned", 0)]["id"]
    assert rows[("computed_torque", 1)]["mse"] == rows[("computed_torque@tuned", 1)]["mse"]
    cells = {(c["law"], c["scenario"]): c["n"] for c in result["cells"]}
    assert cells == {("computed_torque", "paper"): 2, ("computed_torque@tuned", "paper"): 2}


def test_a_tuned_value_near_a_search_bound_is_flagged():
    from ftc_ros.studies.tuning import at_bounds
    space = {"law.k": ("log", 0.1, 10.0, 1.0), "law.v:x": ("scale", 0.1, 10.0, [1.0]),
             "law.p": ("uniform", 0.05, 0.95, 0.5)}
    assert at_bounds({"law.k": 9.9, "law.v:x:scale": 1.0, "law.p": 0.06}, space) == ["law.k (high)", "law.p (low)"]
    assert at_bounds({"law.k": 1.0, "law.v:x:scale": 0.1, "law.p": 0.5}, space) == ["law.v:x (low)"]


def test_the_observers_epsilon_is_searched_on_a_log_scale_around_its_default():
    """eso_eps (0.01) as a fraction in (0, 1) was searched uniformly in [0.01, 0.95]: never below its default, and
    flagged at that bound in every tuned set. A time scale: log-uniform 0.1-10x, the default inside, not flagged."""
    from ftc_ros.studies.tuning import at_bounds, default_params, search_space
    space = search_space("aftc_stsmc", {}, 3)
    kind, lo, hi, default = space["aftc_stsmc.eso_eps"]
    assert (kind, default) == ("log", 0.01) and lo == pytest.approx(0.001) and hi == pytest.approx(0.1)
    assert "aftc_stsmc.eso_eps (low)" not in at_bounds(default_params(space), space)
    assert search_space("aftc_stsmc", {"aftc_stsmc.eso_eps": 0.5}, 3)["aftc_stsmc.eso_eps"][2] == 0.95   # below 1
    assert search_space("aftc_stsmc", {}, 3)["aftc_stsmc.lam"][0] == "uniform"   # a power stays uniform


def test_the_limits_a_law_is_told_are_the_scenarios_never_a_tuned_sets(tmp_path):
    """``aftc_stsmc_aw.torque_limit`` is a setting the law is told (``tuned=False``): ``tune`` never searches it,
    and a tuned entry keeps the scenario's limits even where its set names a value."""
    from ftc_ros.studies.gainsets import tuned_gains
    from ftc_ros.studies.tuning import gains_file, search_space
    assert "aftc_stsmc_aw.torque_limit" not in search_space("aftc_stsmc_aw", {}, 3)
    assert "aftc_stsmc_aw.k1" in search_space("aftc_stsmc_aw", {}, 3)
    suite = tmp_path / "suite"
    (suite / "tuned" / "tx60l").mkdir(parents=True)
    (suite / "tuned" / "tx60l" / "aftc_stsmc_aw.yaml").write_text(gains_file(
        "aftc_stsmc_aw", {"aftc_stsmc_aw.k1": [1.0, 2.0, 3.0], "aftc_stsmc_aw.torque_limit": [1e9] * 3}, "a test"))
    assert tuned_gains(suite, "tx60l", "aftc_stsmc_aw") == {"aftc_stsmc_aw.k1": [1.0, 2.0, 3.0]}
    limits = next(s for s in load_suite(V3, 1, None) if s.name == "tx60l_limits")
    limits.directory = suite
    assert limits.entry_base("aftc_stsmc_aw", "tuned")["aftc_stsmc_aw.torque_limit"] == [126.0, 47.0, 32.0]


def test_a_variant_without_gains_for_a_robot_is_searched_around_its_base_laws_gains_there():
    """pftc_stsmc_bl has the TX60L's three-joint defaults and no section in config/ur5.yaml: its search on the
    UR5 is centred on pftc_stsmc's UR5 gains (said in a line), its own phi at the default; a law whose own
    gains fit keeps them, and a law without a base law is still refused."""
    from ftc_ros.arm.resources import robot_params_file
    from ftc_ros.params.files import load_params_file
    from ftc_ros.studies.tuning import centre_on_base_law
    ur5 = {**load_params_file(robot_params_file("ur5")), "robot_description_file": "ur5"}
    filled, said = centre_on_base_law("pftc_stsmc_bl", ur5, 6)
    assert "centred on pftc_stsmc's gains" in said and filled["pftc_stsmc_bl.k"] == ur5["pftc_stsmc.k"]
    assert "pftc_stsmc_bl.phi" not in filled and "pftc_stsmc_bl.k" not in ur5
    assert centre_on_base_law("pftc_stsmc", ur5, 6) == (ur5, None)
    with pytest.raises(ValueError, match="6 values"):
        centre_on_base_law("pftc_stsmc", {"control_law": "pftc_stsmc"}, 6)

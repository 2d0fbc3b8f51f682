"""docs/reproduction.md from its results: every number on the page is computed here, none typed.

    python scripts/reproduction_page.py --run   # compute docs/reproduction.json (a few minutes), then render
    python scripts/reproduction_page.py         # render the page from docs/templates/reproduction.md + the JSON

The template holds the prose; ``{{table:NAME}}`` is a table made by :data:`TABLES` and
``{{path|fmt}}`` one number of the results (``path`` dotted, ``[i]`` for a list item; ``fmt`` a format
spec such as ``.3e``, ``.2f``, ``.1%``). ``test/test_docs.py`` renders the stored results and fails when
the page differs (a page edited by hand, or results not rendered), and recomputes two runs to catch
results that no longer match the code.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "reproduction.json"
TEMPLATE = ROOT / "docs" / "templates" / "reproduction.md"
PAGE = ROOT / "docs" / "reproduction.md"
ENSEMBLE = 8
#: The paper's laws in its order (the tables' rows and columns).
ORDER = ("ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc")
BASELINES = ("computed_torque", "pd_gravity", "super_twisting", "ndob_ct")
SWEEPS = {"nn_stsmc.eta": [0.0001, 0.001, 0.003, 0.01, 0.03, 0.1, 1.0],
          "aftc_stsmc.eso_eps": [0.002, 0.005, 0.01, 0.02, 0.05, 0.1]}
FLOORS = [("none (the paper's law)", {}), ("\\|E\\| only", {"aftc_stsmc.e_floor": 2e-7}),
          ("\\|E\\| only", {"aftc_stsmc.e_floor": 1e-6}), ("\\|E\\| only", {"aftc_stsmc.e_floor": 1e-5}),
          ("\\|ε\\| only", {"aftc_stsmc.eps_floor": 1e-5}),
          ("both", {"aftc_stsmc.e_floor": 1e-6, "aftc_stsmc.eps_floor": 1e-6}),
          ("both", {"aftc_stsmc.e_floor": 1e-5, "aftc_stsmc.eps_floor": 1e-5})]


# ----- computing --------------------------------------------------------------------------------
def _summary(result) -> dict:
    keep = ("mse", "max_abs_error_before_fault", "max_abs_error_after_fault", "peak_abs_error_after_onset",
            "error_correlation_before_fault", "error_correlation_after_fault", "comparable_to_paper", "control_law",
            "title", "samples", "duration_s")
    return {k: v for k, v in result.summary("simulate").items() if k in keep}


def _surfaces(result) -> dict:
    s = np.abs(np.asarray(result.signals["S"]))
    over = s.max(axis=1) >= 0.8
    return {"max_S": s.max(axis=0).tolist(), "share_over": float(over.mean()),
            "first_over_t": float(result.t[np.argmax(over)]) if over.any() else None}


def _relay(result) -> dict:
    d = np.diff(result.tau_cmd, axis=0)
    return {"mse": list(result.metrics()["mse"].values()), "tv": float(np.abs(d).sum() / (result.t[-1] - result.t[0])),
            "sign_changes": float(np.mean(d[1:] * d[:-1] < 0)),
            "max_e_before": float(np.abs(result.e[result.t < 5.0]).max())}


def compute() -> dict:
    """Every run the page quotes (the commands its text names give the same numbers)."""
    sys.path.insert(0, str(ROOT))
    from ftc_ros.cli.core_commands import run_many
    from ftc_ros.laws import PAPER_LAWS
    from ftc_ros.params.files import load_params_file
    from ftc_ros.results.ensemble import perturbed_params, spread
    from ftc_ros.run.scenario import Scenario
    packaged = load_params_file(None)
    base = {law: {**packaged, "control_law": law} for law in (*PAPER_LAWS, "pftc_stsmc_bl", *BASELINES)}
    singles = dict(zip(base, run_many(list(base.values()), 0)))
    out: dict = {"single": {law: _summary(r) for law, r in singles.items()},
                 "surfaces": {law: _surfaces(singles[law]) for law in PAPER_LAWS},
                 "relay": {law: _relay(singles[law]) for law in ("pftc_stsmc", "pftc_stsmc_bl")}}
    e = np.asarray(singles["ftsmc"].e)[np.asarray(singles["ftsmc"].t) < 5.0]
    out["ftsmc_corr_23_before"] = float(np.corrcoef(e[:, 1], e[:, 2])[0, 1])
    n = Scenario.paper("ftsmc").model.n
    sets = [p for law in PAPER_LAWS for p in perturbed_params(base[law], ENSEMBLE, n)]
    sets += [p for _, extra in FLOORS for p in perturbed_params({**base["aftc_stsmc"], **extra}, ENSEMBLE, n)]
    members = [r.metrics()["mse"] for r in run_many(sets, 0, label=lambda f: f"{f['control_law']} ensemble")]
    chunks = [members[i:i + ENSEMBLE] for i in range(0, len(members), ENSEMBLE)]
    out["ensemble"] = {law: spread(c) for law, c in zip(PAPER_LAWS, chunks)}
    out["floors"] = [{"on": on, "floor": max(extra.values()) if extra else None, **spread(c)}
                     for (on, extra), c in zip(FLOORS, chunks[len(PAPER_LAWS):])]
    bl = [{**base[law], f"{law}.sat_mode": "boundary_layer"} for law in PAPER_LAWS]
    out["boundary_layer"] = {law: list(r.metrics()["mse"].values()) for law, r in zip(PAPER_LAWS, run_many(bl, 0))}
    out["sweeps"] = {}
    for name, values in SWEEPS.items():
        law = name.split(".")[0]
        runs = run_many([{**base[law], name: v} for v in values], 0)
        out["sweeps"][name] = [{"value": v, **_summary(r)} for v, r in zip(values, runs)]
    return out


# ----- tables -----------------------------------------------------------------------------------
def sci(v, spec=".3e") -> str:
    """``v`` in ``spec``; an exponent without its padding zeros and plus sign (2.5e-3, 5e4)."""
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m[1] == "-" else "") + m[2], format(v, spec))


def _e(v, spec=".3e") -> str:
    return sci(v, spec)


def _table2(res: dict) -> str:
    from ftc_ros.results.tables import table2_markdown
    runs = [{**res["single"][law], "ensemble": res["ensemble"][law]} for law in ORDER]
    return table2_markdown(runs).split("\n\n")[0]   # the notes are the page's prose


def _errors(res: dict) -> str:
    from ftc_ros.results.tables import metrics_markdown
    return metrics_markdown([res["single"][law] for law in ORDER])


def _sensitivity(res: dict) -> str:
    rows = ["| law | relative spread of the 20 s MSE | defined to the printed digits? |", "| --- | --- | --- |"]
    for law in ORDER:
        s = res["ensemble"][law]
        rel = [s["std"][j] / abs(s["mean"][j]) for j in s["mean"]]
        verdict = ("yes" if s["max_relative_std"] < 5e-5 else "yes, barely" if not s["shown"] else
                   "**no**: " + ", ".join(f"{r:.1%}" for r in rel) + " on joints 1-3")
        rows.append(f"| {_label(law)} | {sci(s['max_relative_std'], '.1e')} | "
                    f"{verdict} |")
    return "\n".join(rows)


def _label(law: str) -> str:
    from ftc_ros.laws import LAW_TITLES
    return LAW_TITLES.get(law, law)


def _floors(res: dict) -> str:
    rows = ["| floor on | floor [rad] | MSE mean, joints 1-3 | largest relative spread |", "| --- | --- | --- | --- |"]
    for f in res["floors"]:
        mean = ", ".join(sci(v, ".2e") for v in f["mean"].values())
        rows.append(f"| {f['on']} | {'-' if f['floor'] is None else sci(f['floor'], 'g')} | {mean} | "
                    f"{sci(f['max_relative_std'], '.1e')} |")
    return "\n".join(rows)


def _sweep(name: str, ours: float, mark: str):
    def table(res: dict) -> str:
        joints = list(res["sweeps"][name][0]["mse"])
        rows = [f"| {name} | " + " | ".join(f"MSE {j}" for j in joints) + " | " +
                " | ".join(f"peak {j}" for j in joints) + " |", "| --- |" + " --- |" * (2 * len(joints))]
        for row in res["sweeps"][name]:
            label = f"{row['value']:g}" + (f" ({mark})" if row["value"] == ours else "")
            rows.append(f"| {label} | " + " | ".join(_e(v) for v in row["mse"].values()) + " | " +
                        " | ".join(_e(v, ".2e") for v in row["peak_abs_error_after_onset"].values()) + " |")
        return "\n".join(rows)
    return table


def _baselines(res: dict) -> str:
    rows = ["| law | joint 1 | joint 2 | joint 3 |", "| --- | --- | --- | --- |"]
    for law in (*ORDER, *BASELINES):
        s = res["single"][law]
        gains = "tuned" if law in BASELINES else "paper's gains"
        rows.append(f"| {_label(law)} ({gains}) | " + " | ".join(_e(v) for v in s["mse"].values()) + " |")
    return "\n".join(rows)


TABLES = {"table2": _table2, "errors": _errors, "sensitivity": _sensitivity, "floors": _floors,
          "sweep_eta": _sweep("nn_stsmc.eta", 0.01, "paper"), "sweep_eps": _sweep("aftc_stsmc.eso_eps", 0.01, "ours"),
          "baselines": _baselines}


# ----- derived numbers (from the results, and the arm's model: cheap, exact) -----------------------
def derived(res: dict) -> dict:
    """The prose's comparisons, computed from the stored results, and the arm's facts from its model."""
    from ftc_ros.run.scenario import Scenario
    single, sweeps = res["single"], res["sweeps"]
    out: dict = {}
    floors = res["floors"]
    e_only = [f["max_relative_std"] for f in floors if f["on"].startswith("\\|E")]
    out["floor_cut"] = [floors[0]["max_relative_std"] / max(e_only), floors[0]["max_relative_std"] / min(e_only)]
    out["floor_mse_drop"] = max(1 - f["mean"][j] / floors[0]["mean"][j] for f in floors[1:4] for j in f["mean"])
    out["max_S"] = {law: max(v["max_S"]) for law, v in res["surfaces"].items()}
    peaks = {law: list(single[law]["peak_abs_error_after_onset"].values()) for law in ORDER}
    out["peak_range"] = {law: [min(v), max(v)] for law, v in peaks.items()}
    slow = list(sweeps["aftc_stsmc.eso_eps"][-1]["peak_abs_error_after_onset"].values())
    out["slow_observer_peak"] = [min(slow), max(slow)]
    by_eps = {row["value"]: list(row["mse"].values()) for row in sweeps["aftc_stsmc.eso_eps"]}
    ratios = [a / b for v in (0.005, 0.02) for a, b in zip(by_eps[v], by_eps[0.01])]
    out["eps_optimum"] = [min(ratios), max(ratios)]
    before = {law: single[law]["max_abs_error_before_fault"]["joint1"] for law in ("pftc_stsmc", "nn_stsmc")}
    out["relay_vs_nn_before"] = before["pftc_stsmc"] / before["nn_stsmc"]
    out["sync_after_max"] = max(max(single[law]["max_abs_error_after_fault"].values())
                                for law in ("aftc_stsmc", "pftc_stsmc", "nn_stsmc"))
    scenario = Scenario.paper("ftsmc")
    q, _, _ = scenario.trajectory.samples(np.arange(0.0, 20.0, 0.01))
    eig = np.array([np.linalg.eigvalsh(scenario.model.inertia(qk)) for qk in q])
    tau = np.zeros(scenario.model.n)
    tau[1] = 80.0
    out["arm"] = {"eig": [float(eig.min()), float(eig.max())],
                  "joint3_from_bias": float(np.linalg.solve(scenario.model.inertia(q[0]), tau)[2])}
    out["nn_loop_gain"] = 0.001 / (0.01 * out["arm"]["eig"][0])   # Ts / (eta lambda_min), the paper's Ts and eta
    out["readme"] = readme_figures(res)
    return out


def readme_figures(res: dict) -> dict:
    """What the README's "What it found" says, against the printed Table 2 (test/test_reproduction_page.py
    checks the README's words): AFTC's joint 1 (its ensemble mean), the other laws' range of ratios."""
    from ftc_ros.params.paper import TABLE2
    aftc = res["ensemble"]["aftc_stsmc"]["mean"]["joint1"] / TABLE2["aftc_stsmc"]["joint1"]
    others = [res["single"][law]["mse"][j] / TABLE2[law][j] for law in ("ftsmc", "pftc_stsmc", "nn_stsmc")
              for j in TABLE2[law]]
    return {"aftc_joint1": f"joint 1 at {ratio(aftc)}x", "others": f"{ratio(min(others))}x to {ratio(max(others))}x"}


def ratio(v: float) -> str:
    """A ratio as the prose writes it: 1.1, 680, 1.5e5."""
    return f"{v:.2g}" if v < 10 else f"{float(f'{v:.2g}'):.0f}" if v < 1000 else sci(v, ".1e")


# ----- rendering --------------------------------------------------------------------------------
PLACEHOLDER = re.compile(r"\{\{([^}|]+)(?:\|([^}]*))?\}\}")


def lookup(res: dict, path: str):
    """``a.b[2].c`` (or ``a['b.c']``) in the results."""
    value = res
    for part in re.findall(r"\['[^']+'\]|\[\d+\]|[^.\[\]]+", path):
        if part.startswith("['"):
            value = value[part[2:-2]]
        else:
            value = value[int(part[1:-1])] if part.startswith("[") else value[part]
    return value


def render(template: str, res: dict) -> str:
    def one(m: re.Match) -> str:
        key, spec = m.group(1).strip(), (m.group(2) or "").strip()
        if key.startswith("table:"):
            return TABLES[key[6:]](res)
        return sci(lookup(res, key), spec)
    return PLACEHOLDER.sub(one, template)


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    if "--run" in argv:
        RESULTS.write_text(json.dumps(compute(), indent=1, sort_keys=True) + "\n")
    res = json.loads(RESULTS.read_text())
    PAGE.write_text(render(TEMPLATE.read_text(), {**res, "derived": derived(res)}))
    print(f"wrote {PAGE.relative_to(ROOT)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""``ftc-ros tune --law LAW --trials N [--storage URL] [--study NAME] [--out FILE]``: Optuna over a law's gains."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from pathlib import Path

from ..arm.model import RobotModel
from ..arm.resources import default_params_file, robot_urdf
from ..laws import LAWS
from ..results import provenance
from ..run.scenario import Scenario
from ..studies.study import settings_id
from ..studies.tuning import SEARCH_HIGH, SEARCH_LOW
from .argtypes import integer, writable_dir
from .core_commands import add_scenario_options, scenario_params


def cmd_tune(args) -> int:
    """``ftc-ros tune``: Optuna over the law's gains; the best as a complete parameter file."""
    from ..studies.tuning import (
        at_bounds,
        centre_on_base_law,
        default_params,
        failed_runs,
        gains_file,
        gains_of,
        objective_factory,
        open_study,
        parameter_file,
        scenarios,
        search_space,
        training_set,
    )
    try:
        import optuna
    except ImportError:
        raise ValueError("ftc-ros tune needs optuna (./scripts/setup-venv installs it: extra 'studies')") from None
    base = scenario_params(args, args.law)
    n = RobotModel(robot_urdf(base.get("robot_description_file"))).n
    base, centre = centre_on_base_law(args.law, base, n)
    if centre:
        print(centre, file=sys.stderr)
    Scenario.from_params(base)   # every value checked before a trial
    if not 0 < args.search_low <= 1 <= args.search_high:
        raise ValueError("--search-low must be in (0, 1] and --search-high at least 1 (factors of the default gains)")
    space = search_space(args.law, base, n, args.search_low, args.search_high)
    protocol = None
    if args.training:   # the same objective for every law: the training suite, its protocol's failures and limits
        scenario_set, protocol = training_set(Path(args.training), args.law, args.draws)
    else:
        scenario_set = scenarios(base, args.law, args.scenarios, args.seed, n)
    if Path(args.out).is_dir():
        raise ValueError(f"--out {args.out} is a directory; tune writes a parameter file there")
    writable_dir(str(Path(args.out).parent), "--out's directory")   # before any trial
    storage = args.storage or f"sqlite:///{Path(args.out).with_suffix('.db')}"
    settings = settings_id({**base, "scenarios": args.scenarios, "seed": args.seed,   # what changes a trial's value
                            **({"search": [args.search_low, args.search_high]}
                               if (args.search_low, args.search_high) != (SEARCH_LOW, SEARCH_HIGH) else {}),
                            **({"training": [sorted(f.items()) for f in scenario_set]} if args.training else {})})
    kind = "training" if args.training else ("paper" if args.scenarios <= 0 else f"mc{args.scenarios}-seed{args.seed}")
    name = args.study or f"{args.law}-{kind}-{settings}"
    study = open_study(name, storage, args.seed)
    kept = study.user_attrs.get("settings")
    if kept is not None and kept != settings:   # e.g. --duration 0.5 on a study made with --duration 1
        raise ValueError(f"study {name!r} in {storage} was made with other settings (duration, control period, "
                         "overrides, robot, parameter file or scenarios differ); give another --study, or none")
    study.set_user_attr("settings", settings)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    if not study.trials:   # the law's current gains are trial 0: the tuned ones are never worse
        study.enqueue_trial(default_params(space))
    done = len([t for t in study.trials if t.state.is_finished()])
    print(f"tuning {len(space)} gains of {args.law} over {len(scenario_set)} scenario(s); study {name!r} in "
          f"{storage} ({done} trials already)", file=sys.stderr, flush=True)

    def progress(study, trial):
        best = study.best_value if any(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials) else None
        print(f"  trial {trial.number}: {trial.state.name.lower()}"
              f"{f', {trial.value:.3e}' if trial.value is not None else ''}; best {best:.3e}" if best is not None
              else f"  trial {trial.number}: {trial.state.name.lower()}", file=sys.stderr, flush=True)
    with stop_after_trial_on_ctrl_c(study):
        study.optimize(objective_factory(args.law, base, space, scenario_set, protocol), n_trials=args.trials,
                       callbacks=[progress])
    best = study.best_trial
    if failed_runs(best) == len(scenario_set):   # the best failed everywhere: so did every trial; no set to write
        print(f"ftc-ros tune: every scenario failed in all {len(study.trials)} trials of {name!r}: no gains written "
              f"to {args.out} (widen the search, --search-low/--search-high, or give the law gains for this robot)",
              file=sys.stderr)
        return 3
    gains = gains_of(best.params, space)
    header = (f"Tuned by: {provenance.command_line(program='ftc-ros')}\nOptuna study {name!r} in {storage}: "
              f"best of {len(study.trials)} trials, trial {best.number}, objective {best.value:.6e} (mean MSE sum "
              f"over {len(scenario_set)} scenario(s), rad^2)\nSampler: TPE seeded {args.seed}; budget: {args.trials} "
              f"trials this run, {len(study.trials)} in the study")
    bounds = at_bounds(best.params, space)
    header += f"\nAt a search bound: {', '.join(bounds) if bounds else 'none'}" + (f"\n{centre}" if centre else "")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(gains_file(args.law, gains, header) if args.gains_only else
                   parameter_file(Path(args.params_file) if args.params_file else default_params_file(), args.law,
                                  gains, header))
    print(f"best objective {best.value:.4e} (trial {best.number}); gains written to {out}", file=sys.stderr)
    if bounds:
        print(f"at a search bound (the optimum may lie beyond it): {', '.join(bounds)}", file=sys.stderr)
    for key, value in gains.items():
        print(f"  {key}: {value}")
    return 0


@contextlib.contextmanager
def stop_after_trial_on_ctrl_c(study):
    """Ctrl-C once: the trial in progress finishes (no failed trial is left in the study), then the
    best gains so far are written; twice: stop at once (one line, exit 130)."""
    def on_sigint(signum, frame):
        signal.signal(signal.SIGINT, signal.default_int_handler)
        # straight to the file descriptor: a print here, while the main thread is inside one on the same
        # stream (Optuna's log), raises "reentrant call" (the handler runs between its bytecodes)
        os.write(sys.stderr.fileno(), b"\nftc-ros tune: stopping after the current trial (Ctrl-C again to stop now)\n")
        try:
            study.stop()
        except RuntimeError:   # not inside optimize (setting up, or writing the gains): stop at once
            raise KeyboardInterrupt from None
    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def register(sub) -> None:
    p = sub.add_parser("tune", help="search a law's gains with Optuna (MSE over one or many scenarios)",
                       description="Search a law's gains with Optuna: objective = the mean over the scenarios of "
                                   "the sum of Table 2's MSE, penalised beyond the URDF effort limits, a divergence "
                                   "costing 1e3; a trial's scenarios run as one batch. The study lives in an "
                                   "Optuna storage and resumes when rerun; the best gains come out as a complete "
                                   "ROS 2 parameter file for simulate, experiment and the nodes.")
    p.add_argument("--law", required=True, choices=list(LAWS), help="the law whose gains are tuned")
    p.add_argument("--trials", type=integer(1), default=50, help="trials to run now (default 50)")
    p.add_argument("--storage", help="Optuna storage URL (default sqlite:///<--out without suffix>.db; e.g. "
                                     "postgresql://user@host/db to share one study between machines)")
    p.add_argument("--study", help="study name (default <law>-paper or <law>-mc<K>-seed<S>)")
    p.add_argument("--out", default="tuned.yaml", help="the parameter file with the best gains (default tuned.yaml)")
    p.add_argument("--scenarios", type=integer(0), default=0, metavar="K",
                   help="robust tuning: K seeded Monte Carlo fault draws (joint, onset, rho, bias) instead of the "
                        "paper's scenario (default 0: the paper's)")
    p.add_argument("--training", metavar="DIR", help="tune on a training suite (benchmark/suite-v3/training: scenarios "
                                                     "the benchmark never scores) under its suite's protocol: "
                                                     "failures cost 1e3, torque penalised beyond the real limits")
    p.add_argument("--search-low", type=float, default=SEARCH_LOW, metavar="F",
                   help=f"the lowest factor of a positive gain's default searched (default {SEARCH_LOW:g})")
    p.add_argument("--search-high", type=float, default=SEARCH_HIGH, metavar="F",
                   help=f"the highest factor of a positive gain's default searched (default {SEARCH_HIGH:g})")
    p.add_argument("--gains-only", action="store_true",
                   help="write the law's gains alone (a suite's tuned set, benchmark/suite-v3/tuned/ROBOT/LAW.yaml), "
                        "not a complete parameter file")
    p.add_argument("--draws", type=integer(1), default=2, help="--training: draws per training scenario (default 2)")
    p.add_argument("--seed", type=integer(0), default=0, help="seed of the sampler and of the scenario draws "
                                                              "(default 0): the same seed and --trials on a new study "
                                                              "give the same best gains")
    add_scenario_options(p, ensemble=False)
    p.set_defaults(func=cmd_tune)

"""The paper's scenario: the numbers it printed, for comparison only (never targets), and when a run's
parameters are that scenario (:func:`paper_differences`)."""

import numpy as np

from .files import load_params_file

#: Table 2, MSE per joint (rad^2), by our law name.
TABLE2 = {
    "ftsmc": {"joint1": 1.7027e-8, "joint2": 1.5918e-6, "joint3": 2.1176e-6},
    "aftc_stsmc": {"joint1": 6.0705e-11, "joint2": 3.9397e-9, "joint3": 5.9448e-9},
    "pftc_stsmc": {"joint1": 8.4325e-9, "joint2": 1.7215e-8, "joint3": 1.0103e-8},
    "nn_stsmc": {"joint1": 8.4292e-10, "joint2": 2.2357e-9, "joint3": 3.4783e-9},
}

#: The scenario parameters Table 2 depends on, besides the law's own gains.
SCENARIO_PREFIXES = ("fault.", "uncertainty.", "trajectory.")
SCENARIO_NAMES = ("control_period", "integration_step", "initial_positions", "duration")
#: Options beyond the paper's world, with the value that leaves the paper's scenario as it is
#: (torque limits, encoder faults, the lossy link, another robot).
PAPER_OFF = {"actuator.saturate": False, "sensor.enabled": False, "robot_description_file": "", "fault2.enabled": False,
             "payload_scale": 1.0, "fault.kind": "actuator", "fault.intermittent.period": 0.0,
             "link.state_delay_periods": 0, "link.command_delay_periods": 0, "link.state_drop": 0.0,
             "link.command_drop": 0.0}


def _same(ours, paper) -> bool:
    """Equal as configured values (a one-element gain list stands for every joint; 2 == joint2)."""
    if isinstance(paper, str) or isinstance(ours, str):
        return str(ours) == str(paper) or f"joint{ours}" == str(paper)
    if isinstance(paper, bool) or isinstance(ours, bool):
        return ours is paper or ours == paper
    try:
        a, b = np.atleast_1d(np.asarray(ours, float)), np.atleast_1d(np.asarray(paper, float))
        return bool(np.array_equal(np.broadcast_to(a, np.broadcast_shapes(a.shape, b.shape)),
                                   np.broadcast_to(b, np.broadcast_shapes(a.shape, b.shape))))
    except (TypeError, ValueError):
        return ours == paper


def paper_differences(law: str, params: dict, duration_s: float | None = None, events=()) -> list[str]:
    """Why a run is not the paper's Table 2 scenario (empty: it is, and may be compared).

    ``params``: the run's flat parameters; ``duration_s``: its sampled span; ``events``: changes made
    while it ran (``{"t", "node", "name", "value"}``), each of which makes it another experiment.
    """
    ref = load_params_file()
    reasons = []
    if law not in TABLE2:
        reasons.append(f"{law} is not one of the paper's four laws")
    names = [k for k in ref if k.startswith((*SCENARIO_PREFIXES, f"{law}.")) or k in SCENARIO_NAMES]
    for name in names:
        if name == "duration" and duration_s is not None:
            continue
        if name in params and not _same(params[name], ref[name]):
            reasons.append(f"{name} = {params[name]!r} (paper: {ref[name]!r})")
    for name, off in PAPER_OFF.items():
        if params.get(name, off) not in (off, None):
            reasons.append(f"{name} = {params[name]!r} (the paper: {off!r})")
    if duration_s is not None and abs(duration_s - float(ref["duration"])) > 1e-6:
        reasons.append(f"{duration_s:g} s sampled (paper: {float(ref['duration']):g} s)")
    for e in events:
        reasons.append(f"{e['node']} {e['name']} set to {e['value']!r} at {e['t']:.3f} s")
    return reasons

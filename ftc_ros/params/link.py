"""The lossy link's parameters (``link.*`` on /link, and in ``simulate``): declared once, here, below
the run that uses them (:mod:`ftc_ros.run.link`)."""

from __future__ import annotations

from typing import Any

from ..rules import Param, check, choice, integer_in, number_in, probability, rules_of

PARAMS: dict[str, Param] = {
    "link.mode": Param("lockstep", choice(("lockstep", "realtime"), "lockstep: delays in control periods "
                                          "(deterministic); realtime: in seconds, with jitter, duplication and "
                                          "reordering"), read_only=True),
    "link.state_delay_periods": Param(0, integer_in(0, 10_000, "lockstep: the controller sees state k - this")),
    "link.command_delay_periods": Param(0, integer_in(0, 10_000, "lockstep: the plant applies command k - this")),
    "link.state_drop": Param(0.0, probability("a state lost (the controller keeps the last)")),
    "link.command_drop": Param(0.0, probability("a command lost (the plant keeps the last)")),
    "link.seed": Param(0, integer_in(0, 10_000, "seed of the link's draws")),
    "link.state_delay": Param(0.0, number_in(0.0, 10.0, "realtime: delay of /joint_states", "s", "a delay")),
    "link.command_delay": Param(0.0, number_in(0.0, 10.0, "realtime: delay of /joint_commands", "s", "a delay")),
    "link.jitter": Param(0.0, number_in(0.0, 10.0, "realtime: extra uniform delay in [0, jitter]", "s", "a delay")),
    "link.duplicate": Param(0.0, probability("realtime: a message sent twice")),
    "link.reorder": Param(0.0, probability("realtime: a message swapped with the next")),
}
DEFAULTS = {name: p.default for name, p in PARAMS.items()}


def check_link(flat: dict[str, Any]) -> dict[str, Any]:
    """The ``link.*`` values (defaults where not given), or a :class:`ParamError`."""
    p = {k: flat.get(k, v) for k, v in DEFAULTS.items()}
    check(rules_of(PARAMS), p)
    return p

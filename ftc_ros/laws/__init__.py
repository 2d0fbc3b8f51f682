"""The control laws and their registry: the paper's four, plus any found through entry points.

A separate package adds a law without editing ftc_ros (as ros2_control loads controllers as
plugins) by declaring, in its own packaging metadata::

    [project.entry-points."ftc_ros.laws"]
    my_law = "my_package.module:MyLaw"

``MyLaw`` subclasses :class:`ControlLaw` with ``name = "my_law"`` (the entry point's name), a
frozen gains dataclass ``Gains`` and ``equations``; docs/extending.md walks through it. The
simulator, sweeps and the controller node then know ``my_law`` like the built-in ones. A plugin
that cannot be loaded, or is not a law, is reported on stderr and left out; the core keeps working.
"""

from __future__ import annotations

import dataclasses
import sys
from importlib import metadata
from typing import Any

from ..arm.model import RobotModel
from .aftc_stsmc import AftcStsmc, AftcStsmcAntiWindup
from .base import ControlLaw, GainError, build_gains
from .computed_torque import ComputedTorque
from .ftsmc import Ftsmc
from .ndob_ct import NdobComputedTorque
from .nn_stsmc import NnStsmc, NnStsmcRobust
from .pd_gravity import PdGravity
from .pftc_stsmc import PftcStsmc, PftcStsmcBoundary
from .super_twisting import SuperTwisting

ENTRY_POINT_GROUP = "ftc_ros.laws"
#: The paper's four laws: what commands run when no law is named.
PAPER: tuple[type[ControlLaw], ...] = (Ftsmc, AftcStsmc, PftcStsmc, NnStsmc)
#: Baselines from outside the paper (each module cites its source); run when named, or with "all".
BASELINES: tuple[type[ControlLaw], ...] = (ComputedTorque, PdGravity, SuperTwisting, NdobComputedTorque)
#: Robustified variants of the paper's laws, named apart (the paper's stay as printed).
VARIANTS: tuple[type[ControlLaw], ...] = (AftcStsmcAntiWindup, NnStsmcRobust, PftcStsmcBoundary)
BUILTIN: tuple[type[ControlLaw], ...] = PAPER + BASELINES + VARIANTS
PAPER_LAWS: tuple[str, ...] = tuple(cls.name for cls in PAPER)
LAW_TITLES = {
    "ftsmc": "Conventional TSMC",
    "aftc_stsmc": "AFTC S-TSMC",
    "pftc_stsmc": "PFTC S-TSMC",
    "nn_stsmc": "PFTC NN-S-TSMC",
    **{cls.name: cls.title for cls in BASELINES + VARIANTS},
}


def plugin_problem(name: str, cls: Any) -> str | None:
    """Why ``cls`` cannot be the law ``name`` (None: it can)."""
    if not (isinstance(cls, type) and issubclass(cls, ControlLaw)):
        return "not a subclass of ftc_ros.laws.ControlLaw"
    if getattr(cls, "name", None) != name:
        return f"its name attribute is {getattr(cls, 'name', None)!r}, not the entry point's {name!r}"
    if not dataclasses.is_dataclass(getattr(cls, "Gains", None)):
        return "its Gains is not a dataclass"
    return None


def discover(group: str = ENTRY_POINT_GROUP) -> dict[str, type[ControlLaw]]:
    """The built-in laws, then each entry point of ``group`` (a built-in name cannot be replaced)."""
    laws: dict[str, type[ControlLaw]] = {cls.name: cls for cls in BUILTIN}
    for ep in sorted(metadata.entry_points(group=group), key=lambda e: e.name):
        if ep.name in laws:
            if laws[ep.name].__module__ != ep.value.split(":")[0]:
                print(f"ftc_ros: law plugin {ep.name} ({ep.value}) ignored: that name is taken", file=sys.stderr)
            continue
        try:
            cls = ep.load()
        except Exception as exc:  # noqa: BLE001 - a broken plugin must not break the core
            print(f"ftc_ros: law plugin {ep.name} ({ep.value}) ignored: {type(exc).__name__}: {exc}", file=sys.stderr)
            continue
        problem = plugin_problem(ep.name, cls)
        if problem:
            print(f"ftc_ros: law plugin {ep.name} ({ep.value}) ignored: {problem}", file=sys.stderr)
            continue
        laws[ep.name] = cls
        LAW_TITLES.setdefault(ep.name, getattr(cls, "title", ep.name))
    return laws


LAWS: dict[str, type[ControlLaw]] = discover()


def law_class(name: str) -> type[ControlLaw]:
    """The law registered as ``name``; an unknown name raises with the valid ones."""
    try:
        return LAWS[name]
    except KeyError:
        raise GainError(f"unknown control law {name!r}; valid laws: {', '.join(LAWS)}") from None


def gains_for(name: str, flat: dict[str, Any], n: int):
    """Gains of law ``name`` from flat ``{name.gain: value}`` parameters (defaults otherwise)."""
    return build_gains(law_class(name).Gains, name, flat, n)


def make_law(name: str, model: RobotModel, flat: dict[str, Any] | None = None, ts: float = 1e-3) -> ControlLaw:
    """Build law ``name`` for ``model`` with gains from ``flat`` and control period ``ts``."""
    return law_class(name)(model, gains_for(name, flat or {}, model.n), ts)


__all__ = ["ENTRY_POINT_GROUP", "LAWS", "LAW_TITLES", "ControlLaw", "GainError", "discover", "gains_for",
           "law_class", "make_law"]

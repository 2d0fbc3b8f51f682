"""The four control laws of the paper and a registry from name to law."""

from __future__ import annotations

from typing import Any

from ..model import RobotModel
from .aftc_stsmc import AftcStsmc
from .base import ControlLaw, GainError, build_gains
from .ftsmc import Ftsmc
from .nn_stsmc import NnStsmc
from .pftc_stsmc import PftcStsmc

LAWS: dict[str, type[ControlLaw]] = {cls.name: cls for cls in (Ftsmc, AftcStsmc, PftcStsmc, NnStsmc)}
LAW_TITLES = {
    "ftsmc": "Conventional TSMC",
    "aftc_stsmc": "AFTC S-TSMC",
    "pftc_stsmc": "PFTC S-TSMC",
    "nn_stsmc": "PFTC NN-S-TSMC",
}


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


__all__ = ["LAWS", "LAW_TITLES", "ControlLaw", "GainError", "gains_for", "law_class", "make_law"]

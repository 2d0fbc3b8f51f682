"""``--set name=value`` overrides: values parsed as YAML scalars/lists (never evaluated as code)."""

from __future__ import annotations

from typing import Any

from ..params.schema import check_known
from ..wire import yamlio


def parse_override(text: str) -> tuple[str, Any]:
    """``"nn_stsmc.eta=0.02"`` -> ``("nn_stsmc.eta", 0.02)``; ``"fault.enabled=false"`` -> False."""
    name, sep, raw = text.partition("=")
    if not sep or not name.strip():
        raise ValueError(f"--set expects name=value, got {text!r}")
    return name.strip(), yamlio.loads(raw, f"--set {name}")


def parse_overrides(items: list[str] | None) -> dict[str, Any]:
    """Every ``--set``, checked: a name that no node declares is refused with the closest valid ones."""
    parsed = dict(parse_override(item) for item in items or [])
    check_known(parsed, parsed)   # and each value of its parameter's type ('false' is not a bool)
    return parsed


def apply_overrides(flat: dict[str, Any], items: list[str] | None) -> dict[str, Any]:
    """``flat`` with the ``--set`` items applied (after :func:`parse_overrides`' checks)."""
    return {**flat, **parse_overrides(items)}

"""``--set name=value`` overrides: values parsed as YAML scalars/lists (never evaluated as code)."""

from __future__ import annotations

from typing import Any

import yaml


def parse_override(text: str) -> tuple[str, Any]:
    """``"nn_stsmc.eta=0.02"`` -> ``("nn_stsmc.eta", 0.02)``; ``"fault.enabled=false"`` -> False."""
    name, sep, raw = text.partition("=")
    if not sep or not name.strip():
        raise ValueError(f"--set expects name=value, got {text!r}")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        raise ValueError(f"--set {name}: cannot parse value {raw!r}: {exc}") from None
    return name.strip(), value


def apply_overrides(flat: dict[str, Any], items: list[str] | None) -> dict[str, Any]:
    out = dict(flat)
    for item in items or []:
        name, value = parse_override(item)
        out[name] = value
    return out

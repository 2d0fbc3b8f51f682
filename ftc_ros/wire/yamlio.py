"""Strict YAML in: a size bound, no aliases (no "billion laughs"), every error one line.

Files people hand to ftc_ros (parameter files, studies, benchmark scenarios, a recorder's
metadata) and values typed on the command line go through here. ``yaml.safe_load`` never runs
code, but it expands aliases without bound (a 1 kB file of nested aliases takes minutes and
gigabytes) and raises ``yaml.YAMLError``, which is not a ``ValueError``: a bad file came out as a
traceback.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

MAX_FILE_BYTES = 10 * 1024 * 1024   # a parameter or study file is kilobytes; 10 MB is not one


class YamlError(ValueError):
    """A file or value that is not acceptable YAML; the message is one line, naming where."""


class _NoAliases(yaml.SafeLoader):
    """safe_load's loader without aliases (an anchor alone is harmless, ``*ref`` is refused)."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(None, None, "YAML aliases (*name) are not accepted", mark)
        return super().compose_node(parent, index)


# YAML 1.2 numbers, as ROS's own parameter parser reads them: PyYAML (YAML 1.1) reads 1e300 and 1.0e-3
# as strings, which then failed a parameter's type check as "not a number".
_NoAliases.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+
                  |[-+]?\.[0-9_]+[eE][-+]?[0-9]+)$""", re.X),
    list("-+0123456789."))


def _one_line(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    return f"{problem} (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else problem


def loads(text: str, where: str = "value") -> Any:
    """``text`` as YAML (safe types, no aliases); :class:`YamlError` ``"<where>: ..."`` otherwise."""
    try:
        return yaml.load(text, Loader=_NoAliases)  # noqa: S506 - _NoAliases is a SafeLoader
    except yaml.YAMLError as exc:
        raise YamlError(f"{where}: not valid YAML: {_one_line(exc)}") from None


def read_file(path: str | Path, what: str = "file") -> Any:
    """A YAML file: refused when missing, over :data:`MAX_FILE_BYTES`, not text or not YAML."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{what} not found: {path}")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise YamlError(f"{path}: {size / 1e6:.1f} MB is too large for a {what} (at most "
                        f"{MAX_FILE_BYTES / 1e6:.0f} MB)")
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise YamlError(f"{path}: not a text file") from None
    return loads(text, str(path))

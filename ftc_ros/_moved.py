"""Old module names of the flat layout (``ftc_ros.simulator``, ``ftc_ros.model``, ...) kept importable.

An import of an old name loads the module at its new place (:data:`MOVED`) and is that very module
(the same object: a patch through either name is seen through both), with a DeprecationWarning
naming the new place. Plugins written against ``ftc_ros.laws.base`` need nothing: it did not move.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

_GROUPS = {
    "arm": ("model", "plant", "faults", "uncertainty", "sensors", "trajectory", "kinematics", "resources"),
    "laws": ("sync", "chebyshev", "eso", "detection"),
    "run": ("simulator", "plant_run", "controller_run", "scenario", "events", "executor", "link", "bench"),
    "results": ("metrics", "ensemble", "paper", "tables", "report", "figures", "provenance"),
    "wire": ("messages", "cdr", "topics", "timebase", "jsonio", "tfmsg", "live_client"),
}
#: old name -> new name
MOVED: dict[str, str] = {f"ftc_ros.{m}": f"ftc_ros.{g}.{m}" for g, mods in _GROUPS.items() for m in mods}
MOVED.update({"ftc_ros.study_runner": "ftc_ros.studies.runner", "ftc_ros.tuning": "ftc_ros.studies.tuning",
              "ftc_ros.node_params": "ftc_ros.params.schema"})


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old name and hands out the module of the new one."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec):
        new = MOVED[spec.name]
        warnings.warn(f"{spec.name} moved to {new} (docs/extending.md, 'Where things are')", DeprecationWarning,
                      stacklevel=3)
        return importlib.import_module(new)

    def exec_module(self, module):
        """Nothing to run: the module was loaded under its new name."""


def install() -> None:
    """Put the alias finder on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Alias) for f in sys.meta_path):
        sys.meta_path.insert(0, _Alias())   # before any finder that might see a stale file of the old name

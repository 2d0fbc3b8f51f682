"""Which gains a benchmark entry runs: the law's printed (or packaged) gains, or the suite's tuned set.

An entry is a law's name, or ``LAW@tuned``: the same law at the gains ``scripts/tune-suite`` found for
it on the suite's training scenarios (``<suite>/tuned/<robot>/<law>.yaml``, one file per law and
robot, its budget and seed in its comment header). A cell says which gains ran (``gains: printed |
tuned``), and the leaderboard shows a law twice where a tuned set exists (issue 28, item 2).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from ..laws import LAW_TITLES, law_class
from ..laws.base import told_settings
from ..wire import yamlio

TUNED = "tuned"
PRINTED = "printed"
SEPARATOR = "@"


def entry_name(law: str, gains: str = PRINTED) -> str:
    """The leaderboard's name of ``law`` at ``gains``: the law itself, or ``LAW@tuned``."""
    return law if gains == PRINTED else f"{law}{SEPARATOR}{gains}"


def parse_entry(name: str) -> tuple[str, str]:
    """(law, gains) of an entry name; ``ValueError`` for gains other than printed and tuned."""
    law, _, gains = name.partition(SEPARATOR)
    gains = gains or PRINTED
    if gains not in (PRINTED, TUNED):
        raise ValueError(f"{name!r}: an entry is LAW or LAW{SEPARATOR}{TUNED}")
    return law, gains


def robot_key(robot: str) -> str:
    """The tuned sets' directory of a robot (the paper's arm, named by no robot, is ``tx60l``)."""
    return Path(robot).stem if robot else "tx60l"


def tuned_file(suite: Path, robot: str, law: str) -> Path:
    """Where ``law``'s tuned gains for ``robot`` live in ``suite``."""
    return Path(suite) / TUNED / robot_key(robot) / f"{law}.yaml"


def tuned_gains(suite: Path, robot: str, law: str) -> dict[str, Any] | None:
    """``law``'s tuned gains for ``robot`` as flat parameters (``law.name``), or None where the suite has none."""
    path = tuned_file(suite, robot, law)
    if not path.is_file():
        return None
    doc = yamlio.read_file(path, "tuned gains") or {}
    section = ((doc.get("/**") or {}).get("ros__parameters") or {}).get(law)
    if not isinstance(section, dict) or not section:
        raise ValueError(f"{path}: a tuned set is /**: ros__parameters: {law}: {{gains}}")
    told = told_settings(law_class(law).Gains)
    # a setting the law is told (the actuators' limits) is the scenario's, whatever a set says of it
    return {f"{law}.{key}": value for key, value in section.items() if key not in told}


def tuned_laws(suite: Path) -> list[str]:
    """The laws with a tuned set for some robot of ``suite``."""
    return sorted({f.stem for f in (Path(suite) / TUNED).glob("*/*.yaml")})


def entry_title(entry: str) -> str:
    """A plot's name of an entry: the law's title, ``(tuned)`` after it for a tuned entry."""
    law, gains = parse_entry(entry)
    title = LAW_TITLES.get(law, law)
    return title if gains == PRINTED else f"{title} ({gains})"


#: The tuned file's header line that names the gains at a search bound (written by ``ftc-ros tune``).
BOUND_LINE = "# At a search bound: "


def tuned_sets(suite: Path) -> list[dict[str, Any]]:
    """Every tuned set of ``suite``: robot, law, file, and the gains the tuner found at a search bound (its
    header's line; ``None`` for a file that does not say)."""
    out = []
    for path in sorted((Path(suite) / TUNED).glob("*/*.yaml")):
        text = path.read_text()
        lines = text.splitlines()
        said = next((line[len(BOUND_LINE):] for line in lines if line.startswith(BOUND_LINE)), None)
        best = BEST.search(text)
        out.append({"robot": path.parent.name, "law": path.stem, "file": f"{TUNED}/{path.parent.name}/{path.name}",
                    "at_bound": None if said is None else ([] if said == "none" else said.split(", ")),
                    "trials": int(best["trials"]) if best else None, "best_trial": int(best["trial"]) if best else None,
                    "objective": float(best["objective"]) if best else None})
    return out


#: The header's record of the study (``ftc-ros tune``): trials, the best trial and its objective.
BEST = re.compile(r"best of (?P<trials>\d+) trials, trial (?P<trial>\d+), objective (?P<objective>[0-9.eE+-]+)")

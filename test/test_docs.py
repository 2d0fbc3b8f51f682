"""The README's and docs' claims about the repository hold in a fresh clone."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PREFIXES = ("config/", "scripts/", "docs/", "ftc_ros/", "urdf/", "examples/", "foxglove/", "test/", ".ci/")
PATH = re.compile(r"(?<![\w./-])((?:" + "|".join(re.escape(p) for p in PREFIXES) + r")[\w./-]*[\w/])")


def tracked() -> set[str]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    dirs = {str(Path(f).parent) + "/" for f in out}
    for d in list(dirs):   # every ancestor directory too
        parts = Path(d).parts
        dirs |= {"/".join(parts[:i]) + "/" for i in range(1, len(parts))}
    return set(out) | dirs | {d.rstrip("/") for d in dirs}


def named_paths(text: str) -> set[str]:
    return {m.rstrip(".") for m in PATH.findall(text) if not re.search(r"[<>*{}]", m)}


def test_every_path_the_readme_and_docs_name_is_in_the_repository():
    files = tracked()
    missing = {}
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for path in named_paths(doc.read_text()):
            if path not in files and path.rstrip("/") not in files:
                missing.setdefault(doc.name, []).append(path)
    assert not missing, f"paths named in the docs but not in git: {missing}"


def test_the_path_finder_finds_paths():
    assert named_paths("see `config/studies/faults.yaml` and docs/world.md.") == {"config/studies/faults.yaml",
                                                                                 "docs/world.md"}
    assert named_paths("runs/<law>/bag and ftc_ros/*.py") == set()

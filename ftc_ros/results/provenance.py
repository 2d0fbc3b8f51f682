"""What made a run: command line, overrides, parameter file, URDF digest, version, commit, machine.

Every run carries this record (``simulate --json``, ``run.yaml`` and the report of ``experiment``,
the ``provenance`` metadata record of every bag), so that a number can be traced to exactly
what produced it.
"""

from __future__ import annotations

import hashlib
import os
import platform
import shlex
import socket
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path
from typing import Any

from ..arm.resources import default_params_file, default_urdf

PACKAGE_DIR = Path(__file__).resolve().parents[1]


def sha256(path: str | Path) -> str | None:
    """Hex digest of a file's bytes, None when there is no such file."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def package_version() -> str:
    try:
        return metadata.version("ftc_ros")
    except metadata.PackageNotFoundError:
        return "unknown"


def _commit_from_files(where: Path) -> str | None:
    """HEAD's commit read from the ``.git`` directory itself (no subprocess), None outside a checkout."""
    for d in (where, *where.parents):
        git = d / ".git"
        if git.is_file():   # a worktree: "gitdir: <path>"
            git = Path(git.read_text().split(":", 1)[1].strip())
        if not git.is_dir():
            continue
        try:
            head = (git / "HEAD").read_text().strip()
            if not head.startswith("ref:"):
                return head
            ref = head.split(":", 1)[1].strip()
            common = Path((git / "commondir").read_text().strip()) if (git / "commondir").is_file() else Path(".")
            for base in (git, git / common):
                if (base / ref).is_file():
                    return (base / ref).read_text().strip()
                packed = base / "packed-refs"
                if packed.is_file():
                    for line in packed.read_text().splitlines():
                        if line.endswith(" " + ref):
                            return line.split()[0]
        except OSError:
            return None
        return None
    return None


def git_commit(where: Path = PACKAGE_DIR, subprocesses: bool = True) -> str | None:
    """``<sha>`` of the checkout the package runs from (``<sha>-dirty`` with local changes), else None.

    ``subprocesses=False`` (inside a running node: a fork after DDS has started can break Fast DDS's
    shared-memory transport for the peers that come later) reads the commit from ``.git`` and
    cannot tell whether the tree is dirty.
    """
    if not subprocesses:
        return _commit_from_files(where)
    try:
        sha = subprocess.run(["git", "-C", str(where), "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{sha}-dirty" if dirty else sha


def command_line(argv: list[str] | None = None, program: str | None = None) -> str:
    """The command as typed (``ftc-ros experiment --laws ftsmc --set fault.onset=2.0``), shell-quoted."""
    argv = sys.argv if argv is None else argv
    prog = program or (Path(argv[0]).name if argv else "ftc-ros")
    if prog in ("__main__.py", "-m", "-c") or prog.startswith("python"):
        prog = "ftc-ros"
    return shlex.join([prog, *argv[1:]])


def collect(argv: list[str] | None = None, overrides: dict[str, Any] | None = None,
            params_file: str | Path | None = None, urdf: str | Path | None = None,
            program: str | None = None, subprocesses: bool = True) -> dict[str, Any]:
    """The provenance record of a run started now (strict-JSON and YAML friendly).

    ``params_file=""``: not known here (a recorder started by hand does not see the nodes' files;
    their parameters are in the bag's ``parameters/<node>`` metadata).
    """
    known_file = params_file != ""
    params_file = Path(params_file) if params_file else default_params_file()
    urdf = Path(urdf) if urdf else default_urdf()
    return {
        "command": command_line(argv, program),
        "overrides": {k: v for k, v in (overrides or {}).items()},
        "params_file": str(params_file) if known_file else None,
        "params_file_sha256": sha256(params_file) if known_file else None,
        "urdf": str(urdf),
        "urdf_sha256": sha256(urdf),
        "package_version": package_version(),
        "git_commit": git_commit(subprocesses=subprocesses),
        "ros_domain_id": os.environ.get("ROS_DOMAIN_ID", "0"),
        "machine": {"hostname": socket.gethostname(), "platform": platform.platform(),
                    "cpus": os.cpu_count(), "python": platform.python_version()},
        "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


def markdown(record: dict[str, Any]) -> list[str]:
    """The record as report lines."""
    overrides = record.get("overrides") or {}
    lines = [f"- command: `{record.get('command', '?')}`",
             "- overrides: " + (", ".join(f"`{k}={v}`" for k, v in overrides.items()) or "none"),
             f"- parameter file: `{record.get('params_file')}` (sha256 {str(record.get('params_file_sha256'))[:12]})",
             f"- URDF: `{record.get('urdf')}` (sha256 {str(record.get('urdf_sha256'))[:12]})",
             f"- ftc_ros {record.get('package_version')}, commit {record.get('git_commit') or 'none (not a checkout)'}",
             f"- ROS_DOMAIN_ID {record.get('ros_domain_id')}"]
    machine = record.get("machine") or {}
    if machine:
        lines.append(f"- machine: {machine.get('hostname')}, {machine.get('platform')}, {machine.get('cpus')} CPUs, "
                     f"Python {machine.get('python')}")
    lines.append(f"- started: {record.get('started')}")
    return lines

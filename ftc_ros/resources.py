"""Locate the package's data files (URDF, config) in a source tree, a pip prefix or a colcon install."""

import os
import sys
from pathlib import Path

PACKAGE = "ftc_ros"


def share_dir() -> Path:
    """Directory that holds ``urdf/`` and ``config/``.

    Order: the source tree this module sits in (editable install or checkout), then
    ``<sys.prefix>/share/ftc_ros`` (pip), then every ``AMENT_PREFIX_PATH`` entry (colcon).
    """
    source = Path(__file__).resolve().parent.parent
    candidates = [source, Path(sys.prefix) / "share" / PACKAGE]
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            candidates.append(Path(prefix) / "share" / PACKAGE)
    for cand in candidates:
        if (cand / "urdf").is_dir() and (cand / "config").is_dir():
            return cand
    raise FileNotFoundError(f"ftc_ros data (urdf/, config/) not found in any of {candidates}")


def default_urdf() -> Path:
    """The packaged 3-DOF TX60L-like arm."""
    return share_dir() / "urdf" / "tx60l_3dof.urdf"


def default_params_file() -> Path:
    """The paper's Section 4 scenario and Section 4.1 gains, ROS parameter-file format."""
    return share_dir() / "config" / "paper.yaml"

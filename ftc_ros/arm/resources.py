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
    source = Path(__file__).resolve().parents[2]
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


#: Robots of the ``example-robot-data`` package (PyPI) by name: their URDF under its robots/ tree.
EXAMPLE_ROBOTS = {
    "ur3": "ur_description/urdf/ur3_robot.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "ur10": "ur_description/urdf/ur10_robot.urdf",
    "panda": "panda_description/urdf/panda.urdf",   # 7 joints; the two fingers locked (arm/model.py)
    "z1": "z1_description/urdf/z1.urdf",   # 6 joints; its revolute gripper locked (arm/model.py)
}


def example_robots_dir() -> Path | None:
    """``share/example-robot-data/robots`` of the installed example-robot-data wheel (cmeel prefix)."""
    for entry in sys.path:
        cand = Path(entry) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if cand.is_dir():
            return cand
    return None


def robot_urdf(value: str | Path | None) -> Path:
    """A robot given as a URDF path, an ``example-robot-data`` name (``ur5``), or nothing (the packaged arm)."""
    if not value:
        return default_urdf()
    if str(value) in EXAMPLE_ROBOTS:
        base = example_robots_dir()
        if base is None:
            raise FileNotFoundError(f"robot {value!r} comes from the example-robot-data package, which is not "
                                    "installed (pip install example-robot-data; ./scripts/setup-venv does)")
        return base / EXAMPLE_ROBOTS[str(value)]
    path = Path(value)
    if not path.is_file():
        raise FileNotFoundError(f"robot {str(value)!r}: no such URDF file, and not one of the named robots "
                                f"({', '.join(EXAMPLE_ROBOTS)})")
    return path


def robot_params_file(value: str | Path | None) -> Path:
    """The parameter file of a robot: ``config/<name>.yaml`` for a named robot that has one, else the paper's."""
    if value and str(value) in EXAMPLE_ROBOTS and (share_dir() / "config" / f"{value}.yaml").is_file():
        return share_dir() / "config" / f"{value}.yaml"
    return default_params_file()

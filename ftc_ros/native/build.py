"""Build ``plant_step.cpp`` into a shared library next to it (``python -m ftc_ros.native``).

Headers and libraries come from the installed Pinocchio: the ``pin`` wheel's cmeel prefix (with
``cmeel-eigen`` for Eigen's headers), or a ROS 2 / system install (``AMENT_PREFIX_PATH``,
``/usr/include/eigen3``). Compiled without fused multiply-add, so that its arithmetic matches numpy's.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

LIBRARY_NAME = "libftc_plant_step.so"
SOURCE = Path(__file__).with_name("plant_step.cpp")
DEFINES = ["BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"]


def prefixes() -> list[Path]:
    """Where Pinocchio's include/ and lib/ may be: the cmeel prefix first, then ROS and system prefixes."""
    out = [Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix", Path(sys.prefix) / "cmeel.prefix"]
    out += [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    out += [Path("/opt/ros/jazzy"), Path("/usr/local"), Path("/usr")]
    return [p for p in out if (p / "include" / "pinocchio").is_dir()]


def build(out_dir: Path | None = None, verbose: bool = False) -> Path:
    """Compile; returns the library's path. Raises RuntimeError saying what is missing."""
    compiler = os.environ.get("CXX") or shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        raise RuntimeError("no C++ compiler (g++ or c++) on PATH")
    found = prefixes()
    if not found:
        raise RuntimeError("Pinocchio's C++ headers not found (pin wheel's cmeel.prefix, AMENT_PREFIX_PATH, /usr)")
    prefix = found[0]
    eigen = [p for p in (prefix / "include" / "eigen3", Path("/usr/include/eigen3")) if (p / "Eigen").is_dir()]
    if not eigen:
        raise RuntimeError(f"Eigen's headers not found beside {prefix} (pip install cmeel-eigen)")
    libdir = next((prefix / d for d in ("lib", "lib64") if (prefix / d / "libpinocchio_default.so").exists()), None)
    if libdir is None:
        raise RuntimeError(f"libpinocchio_default.so not found under {prefix}")
    out = Path(out_dir or SOURCE.parent) / LIBRARY_NAME
    tmp = out.with_suffix(".so.tmp")
    cmd = [compiler, "-O3", "-std=c++17", "-fPIC", "-shared", "-ffp-contract=off", "-fno-fast-math",
           *[f"-D{d}" for d in DEFINES], f"-I{prefix / 'include'}", f"-I{eigen[0]}", str(SOURCE), "-o", str(tmp),
           f"-L{libdir}", "-lpinocchio_default", f"-Wl,-rpath,{libdir}"]
    if verbose:
        print(" ".join(cmd), file=sys.stderr)
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"compiling {SOURCE.name} failed:\n{res.stderr[-3000:]}")
    os.replace(tmp, out)
    return out

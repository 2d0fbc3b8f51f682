"""Build ``plant_step.cpp`` and ``serial_lanes.cpp`` into a shared library next to them (``python -m ftc_ros.native``).

Headers and libraries come from the installed Pinocchio: the ``pin`` wheel's cmeel prefix (with
``cmeel-eigen`` for Eigen's headers), or a ROS 2 / system install (``AMENT_PREFIX_PATH``,
``/usr/include/eigen3``). Compiled without fused multiply-add, so that its arithmetic matches numpy's.
``serial_lanes.cpp`` (the serial engine over a batch, several runs per vector; no Eigen, so no ABI
shared with Pinocchio's library) is compiled for AVX2 where the building machine has it, and the
library checks at run time that the CPU running it does (else rows go one by one: the same bits).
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
LANES_SOURCE = Path(__file__).with_name("serial_lanes.cpp")   # with serial_aba.hpp, which both include
DEFINES = ["BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"]


def prefixes() -> list[Path]:
    """Where Pinocchio's include/ and lib/ may be: the cmeel prefix first, then ROS and system prefixes."""
    out = [Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix", Path(sys.prefix) / "cmeel.prefix"]
    out += [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    out += [Path("/opt/ros/jazzy"), Path("/usr/local"), Path("/usr")]
    return [p for p in out if (p / "include" / "pinocchio").is_dir()]


def cpu_flags() -> set[str]:
    """The building machine's CPU flags (/proc/cpuinfo; empty where there is none)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    line = next((ln for ln in text.splitlines() if ln.startswith("flags")), "")
    return set(line.partition(":")[2].split())


def lanes_flags(flags: set[str]) -> tuple[list[str], str | None]:
    """Compiler flags for serial_lanes.cpp, and the instruction set the library must find at run time:
    4 runs per AVX2 vector where the machine has AVX2 (no FMA: -mavx2 alone), else 2 per SSE2 vector."""
    override = os.environ.get("FTC_ROS_LANES_FLAGS")   # e.g. "-mavx512f -DFTC_LANES=8" (benchmarks)
    if override is not None:
        isa = next((f[2:] for f in override.split() if f.startswith("-m")), None)
        return override.split(), isa
    if "avx2" in flags:
        return ["-mavx2", "-DFTC_LANES=4"], "avx2"
    return ["-DFTC_LANES=2"], None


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
    common = [compiler, "-O3", "-std=c++17", "-fPIC", "-ffp-contract=off", "-fno-fast-math"]
    lanes, isa = lanes_flags(cpu_flags())
    lanes_object = out.with_suffix(".lanes.o")
    steps = [[*common, *lanes, "-c", str(LANES_SOURCE), "-o", str(lanes_object)],
             [*common, "-shared", *[f"-D{d}" for d in DEFINES], *([f'-DFTC_LANES_ISA="{isa}"'] if isa else []),
              f"-I{prefix / 'include'}", f"-I{eigen[0]}", str(SOURCE), str(lanes_object), "-o", str(tmp),
              f"-L{libdir}", "-lpinocchio_default", f"-Wl,-rpath,{libdir}"]]
    try:
        for cmd in steps:
            if verbose:
                print(" ".join(cmd), file=sys.stderr)
            res = subprocess.run(cmd, capture_output=True, text=True)
            if res.returncode != 0:
                raise RuntimeError(f"compiling {Path(cmd[-1 if cmd[-2] == '-o' else -3]).name} failed:\n"
                                   f"{res.stderr[-3000:]}")
    finally:
        lanes_object.unlink(missing_ok=True)
    os.replace(tmp, out)
    return out

"""`ros2 run` after a pip install: ament index marker, share/ftc_ros and lib/ftc_ros executables."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from ftc_ros.native import backend
from ftc_ros.nodes import NODES  # the one node list

ROOT = Path(__file__).resolve().parent.parent
PREFIX = Path(sys.prefix)


def test_setup_py_declares_every_node_the_package_starts():
    """setup.py's executables (console scripts, lib/ftc_ros launchers) are the graph runner's nodes."""
    import ast
    tree = ast.parse((ROOT / "setup.py").read_text())
    declared = next(ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
                    and any(getattr(t, "id", None) == "NODES" for t in n.targets))
    assert declared == list(NODES)
    assert all((ROOT / "ftc_ros" / "entry" / name).is_file() for name in declared)


def test_ament_index_finds_the_package_in_the_venv():
    code = ("from ament_index_python.packages import get_package_prefix, get_package_share_directory;"
            "print(get_package_prefix('ftc_ros')); print(get_package_share_directory('ftc_ros'))")
    env = dict(os.environ, AMENT_PREFIX_PATH=str(PREFIX))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    prefix, share = out.stdout.split()
    assert Path(prefix) == PREFIX
    assert (Path(share) / "package.xml").is_file()
    assert (Path(share) / "urdf" / "tx60l_3dof.urdf").is_file() and (Path(share) / "config" / "paper.yaml").is_file()


@pytest.mark.parametrize("exe", NODES)
def test_each_executable_in_lib_runs(exe):
    path = PREFIX / "lib" / "ftc_ros" / exe   # where `ros2 run ftc_ros <exe>` looks
    assert path.is_file() and os.access(path, os.X_OK)
    out = subprocess.run([str(path), "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert exe in out.stdout and "parameters" in out.stdout


def test_wheel_carries_index_marker_and_executable_launchers(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w",
                    str(tmp_path), str(ROOT)], check=True, capture_output=True, timeout=300)
    wheel = next(tmp_path.glob("ftc_ros-*.whl"))
    with zipfile.ZipFile(wheel) as zf:
        infos = {i.filename.split(".data/data/", 1)[-1]: i for i in zf.infolist() if ".data/data/" in i.filename}
        names = set(zf.namelist())
    # the compiled step's sources, and the library build_py compiled from them (both of its parts)
    assert {f"ftc_ros/native/{f}" for f in ("plant_step.cpp", "serial_lanes.cpp", "serial_aba.hpp")} <= names
    if backend() == "native":
        assert "ftc_ros/native/libftc_plant_step.so" in names
        assert not any(n.endswith(".lanes.o") for n in names)
    assert "share/ament_index/resource_index/packages/ftc_ros" in infos
    assert "share/ftc_ros/package.xml" in infos and "share/ftc_ros/config/paper.yaml" in infos
    for exe in NODES:
        info = infos[f"lib/ftc_ros/{exe}"]
        assert (info.external_attr >> 16) & 0o111, f"{exe} lost its run bit in the wheel"


def test_the_lanes_are_built_for_what_the_machine_has(monkeypatch):
    """build.py's rule for serial_lanes.cpp: AVX2 (four runs per vector, no FMA) where /proc/cpuinfo
    lists it, else the x86-64 baseline; FTC_ROS_LANES_FLAGS overrides; and the library loaded here
    steps a batch in as many lanes as it says."""
    from ftc_ros.native import batch_lanes
    from ftc_ros.native.build import cpu_flags, lanes_flags
    monkeypatch.delenv("FTC_ROS_LANES_FLAGS", raising=False)
    assert lanes_flags({"sse2", "avx", "avx2", "fma"}) == (["-mavx2", "-DFTC_LANES=4"], "avx2")
    assert lanes_flags({"sse2", "avx"}) == (["-DFTC_LANES=2"], None)
    assert lanes_flags(set()) == (["-DFTC_LANES=2"], None)
    monkeypatch.setenv("FTC_ROS_LANES_FLAGS", "-mavx512f -DFTC_LANES=8")
    assert lanes_flags({"avx2"}) == (["-mavx512f", "-DFTC_LANES=8"], "avx512f")
    if backend() == "native":
        assert batch_lanes() == (4 if "avx2" in cpu_flags() else 2)

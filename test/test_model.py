"""The Pinocchio model of the packaged arm (Table 1), and its URDF."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ftc_ros.arm.resources import default_urdf

RNG = np.random.default_rng(7)


def test_joint_names_and_masses_from_table1(arm):
    assert arm.n == 3 and arm.joint_names == ["joint1", "joint2", "joint3"]
    masses = [arm.model.inertias[i].mass for i in range(1, 4)]
    assert masses == pytest.approx([19.6, 15.2, 23.1])


def test_joint_axes_vertical_then_two_parallel_horizontal(arm):
    # gravity cannot act on joint 1 (vertical axis), acts on joints 2 and 3 off the upright pose
    g = arm.gravity(np.array([0.3, 0.4, -0.5]))
    assert abs(g[0]) < 1e-12 and abs(g[1]) > 1 and abs(g[2]) > 0.1


@pytest.mark.parametrize("trial", range(20))
def test_inertia_symmetric_positive_definite(arm, trial):
    m = arm.inertia(RNG.uniform(-np.pi, np.pi, 3))
    assert np.array_equal(m, m.T)
    assert np.all(np.linalg.eigvalsh(m) > 0)


@pytest.mark.parametrize("trial", range(20))
def test_forward_dynamics_consistent_with_M_and_H(arm, trial):
    q, qd, tau = RNG.uniform(-np.pi, np.pi, 3), RNG.uniform(-2, 2, 3), RNG.uniform(-50, 50, 3)
    qdd = arm.forward_dynamics(q, qd, tau)
    m, h = arm.inertia_and_bias(q, qd)
    assert np.allclose(m @ qdd + h, tau, rtol=0, atol=1e-9)


def test_urdf_passes_check_urdf():
    tool = shutil.which("check_urdf") or str(Path(sys.executable).parent / "check_urdf")
    if not Path(tool).exists():
        pytest.skip("check_urdf not installed")
    out = subprocess.run([tool, str(default_urdf())], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0 and "Successfully Parsed" in out.stdout


def test_urdf_is_what_the_generator_writes(tmp_path):
    gen = Path(__file__).parent.parent / "scripts" / "make_urdf.py"
    subprocess.run([sys.executable, str(gen), str(tmp_path / "a.urdf")], check=True, capture_output=True)
    assert (tmp_path / "a.urdf").read_text() == default_urdf().read_text()


def test_missing_urdf_is_a_clear_error(tmp_path):
    from ftc_ros.arm.model import RobotModel
    with pytest.raises(FileNotFoundError, match="URDF not found"):
        RobotModel(tmp_path / "nope.urdf")


def test_the_compiled_plant_step_gives_the_numbers_of_the_numpy_one():
    """ftc_ros.native (C++ RK4, Pinocchio's C++ ABA) against Plant's numpy loop, bit for bit,
    over 300 periods through the fault onset, uncertainty on."""
    from ftc_ros.native import backend
    from ftc_ros.run.scenario import Scenario
    if backend() != "native":
        pytest.skip("the compiled plant step is not built here (python -m ftc_ros.native)")
    sc = Scenario.paper("ftsmc", **{"fault.onset": 0.1})
    fast, slow = sc.make_plant(), sc.make_plant()
    slow.use_numpy_integrator()
    assert (fast.backend, slow.backend) == ("native", "numpy")
    rng = np.random.default_rng(7)
    for _ in range(300):
        tau = rng.normal(0, 30, 3)
        fast.advance(tau)
        slow.advance(tau)
        assert np.array_equal(fast.q, slow.q) and np.array_equal(fast.qd, slow.qd)

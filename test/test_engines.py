"""MuJoCo as the plant's second engine: the same arm, the same RK4, faults, uncertainty and
saturation around MuJoCo's forward dynamics instead of Pinocchio's."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from ftc_ros.arm.engines import MujocoDynamics, urdf_for_mujoco
from ftc_ros.arm.model import RobotModel
from ftc_ros.arm.resources import default_urdf
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

pytest.importorskip("mujoco")


def test_mujoco_forward_dynamics_equal_pinocchio_aba():
    model = RobotModel(default_urdf())
    mj = MujocoDynamics(model.urdf_path, model.joint_names)
    rng = np.random.default_rng(1)
    for _ in range(50):
        q, qd, tau = rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3), rng.uniform(-100, 100, 3)
        expected = pin.aba(model.model, model.model.createData(), q, qd, tau)
        assert np.allclose(mj.qdd(q, qd, tau), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_visual_and_collision_geometry_is_removed_before_mujoco_compiles(tmp_path):
    text = default_urdf().read_text().replace(
        '<link name="link1">', '<link name="link1"><visual><geometry><mesh filename="package://arm/link1.dae"/>'
                               '</geometry></visual><collision><geometry><mesh filename="package://arm/link1.stl"/>'
                               '</geometry></collision>')
    urdf = tmp_path / "with_meshes.urdf"
    urdf.write_text(text)
    assert "mesh" not in urdf_for_mujoco(urdf)
    MujocoDynamics(urdf, ["joint1", "joint2", "joint3"])   # compiles: no .dae, no package:// path to resolve
    with pytest.raises(ValueError, match="no joints"):
        MujocoDynamics(urdf, ["joint1", "joint2", "elbow"])


@pytest.mark.parametrize("law", ["ftsmc", "pftc_stsmc", "nn_stsmc"])
def test_the_paper_scenario_on_mujoco_gives_pinocchio_mse_within_one_percent(law):
    """The fault moved to 1 s of a 3 s run (the full 20 s run: docs/arm-model.md)."""
    runs = {engine: simulate(Scenario.paper(law, duration=3.0, **{"fault.onset": 1.0, "engine": engine}))
            for engine in ("pinocchio", "mujoco")}
    ours, theirs = (np.array(list(r.metrics()["mse"].values())) for r in (runs["pinocchio"], runs["mujoco"]))
    assert np.all(np.abs(theirs / ours - 1.0) < 0.01), (ours, theirs)
    assert not np.array_equal(runs["pinocchio"].q, runs["mujoco"].q)   # two engines, not one twice

"""n joints, not 3: every law and the simulator run a 4-DOF arm given only its URDF and n-long gains."""

import numpy as np
import pytest

from ftc_ros.arm.model import RobotModel
from ftc_ros.laws import LAWS
from ftc_ros.params.files import load_params_file
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

LINK = """  <link name="l{i}"><inertial><origin xyz="0 0 0.15"/><mass value="{m}"/>
    <inertia ixx="0.4" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.3"/></inertial></link>
  <joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="l{i}"/>
    <origin xyz="0 0 {z}"/><axis xyz="{axis}"/><limit lower="-3" upper="3" effort="500" velocity="10"/></joint>
"""


@pytest.fixture(scope="module")
def arm4(tmp_path_factory):
    body = "".join(LINK.format(i=i, m=9.0 - i, parent="base" if i == 1 else f"l{i - 1}", z=0.0 if i == 1 else 0.3,
                               axis="0 0 1" if i == 1 else "0 1 0") for i in range(1, 5))
    path = tmp_path_factory.mktemp("urdf") / "arm4.urdf"
    path.write_text(f'<?xml version="1.0"?>\n<robot name="arm4">\n  <link name="base"/>\n{body}</robot>\n')
    return RobotModel(path)


@pytest.mark.parametrize("law", LAWS)
def test_each_law_tracks_on_a_four_joint_arm(arm4, law):
    assert arm4.n == 4 and arm4.joint_names == ["j1", "j2", "j3", "j4"]
    # the scenario of config/paper.yaml, minus its 3-joint gain vectors: the laws' own defaults broadcast to n
    flat = {k: v for k, v in load_params_file().items() if not k.startswith(tuple(f"{name}." for name in LAWS))}
    flat.update({"control_law": law, "duration": 3.0, "initial_positions": [0.05, -0.05, 0.05, -0.05],
                 "trajectory.amplitude": [0.3, 0.2, 0.2, 0.1], "trajectory.offset": [-0.3, -0.2, -0.2, -0.1],
                 "uncertainty.coulomb": [0.1] * 4, "uncertainty.viscous": [0.1] * 4,
                 "fault.joint": "j3", "fault.onset": 1.5, "fault.bias.amplitude": 5.0,
                 "ftsmc.k1": [60.0] * 4, "aftc_stsmc.k1": [60.0] * 4, "pftc_stsmc.k": [60.0] * 4,
                 "nn_stsmc.k": [60.0] * 4, "aftc_stsmc_aw.k1": [60.0] * 4, "nn_stsmc_robust.k": [60.0] * 4,
                 "pftc_stsmc_bl.k": [60.0] * 4})
    r = simulate(Scenario.from_params(flat, model=arm4))
    assert r.q.shape == (3001, 4) and np.all(np.isfinite(r.q))
    assert np.abs(r.e[(r.t > 1.0) & (r.t < 1.5)]).max() < 0.5 * np.abs(r.e[0]).max()   # decays before the fault
    assert np.abs(r.e).max() < 0.5                                                     # bounded with it
    assert not np.array_equal(r.tau_delivered[:, 2], r.tau_cmd[:, 2])                  # the fault acts on j3

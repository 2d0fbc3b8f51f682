"""A locked joint (fault.kind: locked): a brake holds the joint at its position from the onset, the
arm moves on with the others."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from ftc_ros.arm.faults import FaultSet, JointLock
from ftc_ros.params.objects import fault_from_params
from ftc_ros.params.records import PlantParams
from ftc_ros.rules import ParamError
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

LOCK = {"fault.kind": "locked", "fault.joint": "joint2", "fault.onset": 0.5}


def test_the_locked_joint_stays_where_it_was_at_the_onset():
    res = simulate(Scenario.paper("aftc_stsmc", duration=1.5, **LOCK))
    k = 500   # the first period at or after 0.5 s
    assert np.all(res.q[k:, 1] == res.q[k, 1]) and np.all(res.qd[k + 1:, 1] == 0.0)
    assert not np.all(res.q[k:, 0] == res.q[k, 0])   # the others move on
    assert np.all(np.isfinite(res.q))


def test_the_free_joints_move_as_the_arm_with_that_joint_fixed(arm):
    """Hand check: the arm with joint 2 locked at q2 is the 2-joint arm Pinocchio reduces it to
    (buildReducedModel at that configuration); RK4 on its ABA gives the same motion."""
    from ftc_ros.arm.plant import Plant
    q0 = np.array([0.3, -0.4, 0.6])
    plant = Plant(arm, FaultSet([], n=3, locks=[JointLock(1, 0.0)]), q0=q0)
    tau = np.array([5.0, 0.0, -3.0])
    for _ in range(20):
        plant.advance(tau)
    reduced = pin.buildReducedModel(arm.model, [arm.model.getJointId("joint2")], q0)
    data = reduced.createData()
    x, h = np.array([0.3, 0.6, 0.0, 0.0]), plant.h

    def f(x):
        return np.concatenate((x[2:], pin.aba(reduced, data, x[:2], x[2:], tau[[0, 2]])))
    for _ in range(20 * plant.substeps):
        k1 = f(x)
        k2 = f(x + 0.5 * h * k1)
        k3 = f(x + 0.5 * h * k2)
        k4 = f(x + h * k3)
        x = x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
    assert plant.q[1] == -0.4 and plant.qd[1] == 0.0
    assert np.allclose(plant.q[[0, 2]], x[:2], rtol=0, atol=1e-12)
    assert np.allclose(plant.qd[[0, 2]], x[2:], rtol=0, atol=1e-10)


def test_the_lock_is_the_same_on_mujoco():
    pytest.importorskip("mujoco")
    runs = [simulate(Scenario.paper("ftsmc", duration=1.0, engine=engine, **LOCK))
            for engine in ("pinocchio", "mujoco")]
    assert np.allclose(runs[0].q, runs[1].q, rtol=0, atol=1e-9)


def test_a_fault_kind_is_checked():
    names = ["joint1", "joint2", "joint3"]
    assert fault_from_params({"fault.enabled": True, **LOCK}, names).locks == (JointLock(1, 0.5),)
    with pytest.raises(ParamError, match="fault.kind must be one of actuator, free, locked"):   # its one rule
        PlantParams.build({"fault.enabled": True, "fault.kind": "frozen"}, names)

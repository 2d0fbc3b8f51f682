"""The compiled step's own articulated-body algorithm (engine ``serial``) against Pinocchio's."""

import numpy as np
import pinocchio as pin
import pytest

from ftc_ros.arm.model import RobotModel
from ftc_ros.arm.resources import default_urdf, robot_urdf
from ftc_ros.native import NativeIntegrator, backend
from ftc_ros.run.batch import simulate_batch
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

pytestmark = pytest.mark.skipif(backend() != "native", reason="the compiled step is not built")


@pytest.mark.parametrize("robot", [None, "ur5", "panda", "z1"])
def test_the_serial_aba_is_pinocchios_within_round_off(robot):
    """Random states, velocities and torques on four arms (3, 6, 7 and 6 revolute joints, aligned and
    unaligned axes): q_ddot agrees to a few 1e-15 of its size."""
    model = RobotModel(robot_urdf(robot) if robot else default_urdf())
    native = NativeIntegrator.create(model.model)
    assert native.use_serial(True)
    rng = np.random.default_rng(7)
    for _ in range(200):
        q, qd, tau = rng.uniform(-2, 2, model.n), rng.uniform(-3, 3, model.n), rng.uniform(-50, 50, model.n)
        reference = pin.aba(model.model, model.data, q, qd, tau)
        ours = native.serial_qdd(q, qd, tau)
        assert np.max(np.abs(ours - reference)) <= 1e-13 * max(1.0, np.max(np.abs(reference)))


def test_the_serial_engine_refuses_an_arm_it_cannot_integrate():
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelPZ(), pin.SE3.Identity(), "slider")
    model.appendBodyToJoint(joint, pin.Inertia.FromSphere(1.0, 0.1), pin.SE3.Identity())
    native = NativeIntegrator.create(model)
    assert native is not None and not native.use_serial(True) and native.use_serial(False)


def test_a_serial_run_is_the_reference_run_within_round_off_and_batches_bit_for_bit():
    """engine serial: the same run as Pinocchio's up to round-off (FTSMC's loop does not amplify it), and
    its batched rows are its single runs bit for bit."""
    scenarios = [Scenario.paper("ftsmc", duration=1.0, engine="serial", **{"fault.onset": t}) for t in (0.3, 0.6)]
    single = simulate(scenarios[0])
    assert single.run["integrator"] == "serial"
    reference = simulate(Scenario.paper("ftsmc", duration=1.0, **{"fault.onset": 0.3}))
    assert not np.array_equal(single.q, reference.q)
    assert np.max(np.abs(single.q - reference.q)) < 1e-12
    for batched, scenario in zip(simulate_batch(scenarios), scenarios):
        assert np.array_equal(batched.q, simulate(scenario).q) and np.array_equal(batched.tau_cmd,
                                                                                  simulate(scenario).tau_cmd)


@pytest.mark.parametrize("robot", [None, "ur5", "panda", "z1"])
@pytest.mark.parametrize("rows", [1, 2, 5, 8])
def test_the_serial_engines_lanes_are_its_rows_one_by_one_bit_for_bit(robot, rows):
    """A batch through the lanes (four runs per vector, a last group padded with copies of its last row)
    against each row advanced alone: the same bits, on arms of 3-7 joints with aligned and unaligned axes,
    each row with its own state, torques, friction."""
    model = RobotModel(robot_urdf(robot) if robot else default_urdf())
    native = NativeIntegrator.create(model.model)
    assert native.use_serial(True)
    rng = np.random.default_rng(rows)
    n = model.n
    x = np.ascontiguousarray(rng.uniform(-1, 1, (rows, 2 * n)))
    loads = np.ascontiguousarray(rng.uniform(-20, 20, (rows, 21, n)))
    coulomb = np.ascontiguousarray(rng.uniform(0, 2, (rows, n)))
    viscous = np.ascontiguousarray(rng.uniform(0, 1, (rows, n)))
    alone = [native.advance(x[r, :n], x[r, n:], loads[r], coulomb[r], viscous[r], 1e-4, 10) for r in range(rows)]
    batch = x.copy()
    native.advance_batch(batch, loads, coulomb, viscous, 1e-4, 10)
    for r, (q, qd) in enumerate(alone):
        assert np.array_equal(batch[r, :n], q) and np.array_equal(batch[r, n:], qd), r
    assert not np.array_equal(batch, x)   # it moved

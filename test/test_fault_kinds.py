"""The fault classes past Eq. 55: a free-swinging joint (no torque from the onset, a kind of its own) and
intermittent faults (on/off windows), each through the single run, the batch and the parameters alike."""

import numpy as np
import pytest

from ftc_ros.arm.faults import ActuatorFault, BatchFaults, FaultError, FaultSet, Signal, free_joint
from ftc_ros.params.records import PlantParams
from ftc_ros.run.batch import simulate_batch
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate

NAMES = ["joint1", "joint2", "joint3"]
TAU = np.array([10.0, -20.0, 5.0])


def test_a_free_joint_delivers_no_torque_from_its_onset():
    faults = FaultSet([free_joint(1, 0.5)], n=3)
    assert faults.delivered(0.4, TAU).tolist() == TAU.tolist()
    assert faults.delivered(0.5, TAU).tolist() == [10.0, 0.0, 5.0]
    table = faults.delivered_table(np.array([0.45, 0.5, 0.55]), TAU)
    assert table[:, 1].tolist() == [-20.0, 0.0, 0.0]
    with pytest.raises(FaultError, match="free joint"):
        ActuatorFault(1, 0.5, Signal("constant", 0.5), free=True)
    with pytest.raises(FaultError, match="lock-in-place"):   # Eq. 2's own faults still may not reach rho = 1
        ActuatorFault(1, 0.5, Signal("constant", 1.0))


def test_an_intermittent_fault_acts_only_in_its_windows():
    f = ActuatorFault(0, 1.0, Signal("constant", 0.5), Signal("constant", 2.0), period=1.0, duty=0.25)
    times = np.array([0.9, 1.0, 1.2, 1.25, 1.9, 2.0, 2.1, 2.3])
    expected = [f.active(t) for t in times]
    assert expected == [False, True, True, False, False, True, True, False]
    table = FaultSet([f], n=3).delivered_table(times, TAU)
    assert table[:, 0].tolist() == [7.0 if on else 10.0 for on in expected]   # (1 - 0.5) 10 + 2
    batch = BatchFaults([FaultSet([f], n=3), FaultSet(n=3)]).tables(times, np.stack([TAU, TAU]))
    assert np.array_equal(batch[0], table) and np.array_equal(batch[1], np.tile(TAU, (times.size, 1)))


def test_the_parameters_say_it_and_refuse_a_window_of_nothing():
    plant = PlantParams.build({"fault.kind": "free", "fault.intermittent.period": 2.0}, NAMES)
    assert plant.fault_kind == "free" and plant.fault_intermittent_duty == 0.5
    with pytest.raises(ValueError, match="fault.intermittent.duty"):
        PlantParams.build({"fault.intermittent.period": 2.0, "fault.intermittent.duty": 0.0}, NAMES)
    with pytest.raises(ValueError, match="fault.kind must be one of actuator, free, locked"):
        PlantParams.build({"fault.kind": "broken"}, NAMES)


def _run(**values):
    return Scenario.paper("ftsmc", duration=2.0, **{"fault.onset": 1.0, **values})


def test_a_free_joint_swings_in_the_simulator_and_the_batch_has_the_single_runs_bits():
    free, windows = _run(**{"fault.kind": "free"}), _run(**{"fault.intermittent.period": 0.2})
    single = [simulate(free), simulate(windows)]
    after = single[0].t >= 1.0
    assert np.all(single[0].tau_delivered[after, 1] == 0.0) and np.any(single[0].tau_cmd[after, 1] != 0.0)
    assert np.array_equal(single[0].tau_delivered[~after], single[0].tau_cmd[~after])
    permanent = simulate(_run())
    assert not np.array_equal(single[1].q, permanent.q)   # the windows change the run
    for one, batched in zip(single, simulate_batch([free, windows])):
        assert np.array_equal(one.q, batched.q) and np.array_equal(one.tau_delivered, batched.tau_delivered)
    assert free.params["fault.kind"] == "free"

"""Faults (Eq. 2, Eq. 55) and uncertainty (Eq. 46)."""

import math

import numpy as np
import pytest

from ftc_ros.arm.faults import ActuatorFault, FaultError, FaultSet, Signal, paper_fault
from ftc_ros.arm.uncertainty import Uncertainty
from ftc_ros.params.files import load_params_file
from ftc_ros.params.objects import fault_from_params

TAU = np.array([10.0, 20.0, 30.0])


def test_eq55_before_onset_is_fault_free():
    assert np.array_equal(FaultSet([paper_fault()]).delivered(4.999, TAU), TAU)


@pytest.mark.parametrize("t", [5.0, 5.25, 6.5, 7.0, 13.3])
def test_eq55_values(t):
    rho = 0.5 * math.sin(math.pi * t)
    bias = 80 * math.sin(math.pi * (t - 5) / 2)
    out = FaultSet([paper_fault()]).delivered(t, TAU)
    assert out[0] == TAU[0] and out[2] == TAU[2]
    assert out[1] == pytest.approx((1 - rho) * 20.0 + bias, abs=1e-12)


def test_eq55_at_6s_by_hand():
    # rho2(6) = 0.5 sin(6 pi) = 0; f2(6) = 80 sin(pi / 2) = 80
    assert FaultSet([paper_fault()]).delivered(6.0, TAU)[1] == pytest.approx(20.0 + 80.0)


def test_packaged_params_give_exactly_eq55():
    flat = load_params_file()
    ours = fault_from_params(flat, ["joint1", "joint2", "joint3"])
    times = np.linspace(0, 20, 4001)
    expect = FaultSet([paper_fault()])
    assert all(np.array_equal(ours.delivered(t, TAU), expect.delivered(t, TAU)) for t in times)


def test_vectorised_table_equals_pointwise():
    fs = FaultSet([paper_fault()])
    times = 4.9995 + 0.00005 * np.arange(21)
    table = fs.delivered_table(times, TAU)
    assert np.allclose(table, [fs.delivered(t, TAU) for t in times], rtol=0, atol=1e-12)


@pytest.mark.parametrize("rho", [Signal("constant", offset=1.0), Signal("sine", offset=0.6, amplitude=0.4, omega=1.0)])
def test_lock_in_place_refused(rho):
    with pytest.raises(FaultError, match="lock-in-place"):
        ActuatorFault(joint=1, onset=5.0, rho=rho)


def test_constant_fault_and_unknown_form():
    f = ActuatorFault(joint=0, onset=1.0, rho=Signal("constant", offset=0.25), bias=Signal("constant", offset=-3.0))
    assert FaultSet([f]).delivered(2.0, TAU)[0] == pytest.approx(0.75 * 10 - 3)
    with pytest.raises(FaultError, match="unknown signal form"):
        Signal("exp")


def test_bad_joint_refused():
    with pytest.raises(FaultError, match="unknown fault joint"):
        fault_from_params({"fault.enabled": True, "fault.joint": "elbow"}, ["joint1", "joint2"])


def test_uncertainty_eq46_with_sign_zero():
    xi = Uncertainty.paper()(np.array([0.0, -0.1, 0.2]), np.array([1.0, 2.0, 3.0]))
    assert np.allclose(xi, [0.0 + 0.3, -0.3 + 0.6, 0.32 + 0.6])


def test_a_ramp_grows_from_offset_to_offset_plus_amplitude_over_ramp_time():
    from ftc_ros.arm.faults import Signal
    ramp = Signal("ramp", offset=0.1, amplitude=0.8, ramp_time=2.0, time_origin="onset")
    assert [ramp(t, onset=3.0) for t in (2.0, 3.0, 4.0, 5.0, 9.0)] == pytest.approx([0.1, 0.1, 0.5, 0.9, 0.9])
    t = np.linspace(0.0, 10.0, 101)
    assert np.array_equal(ramp.values(t, 3.0), np.array([ramp(x, 3.0) for x in t]))
    assert ramp.upper_bound() == pytest.approx(0.9)
    with pytest.raises(FaultError, match="ramp_time"):
        Signal("ramp", amplitude=0.5, ramp_time=0.0)


def test_two_fault_slots_act_together_on_two_joints_and_never_on_one():
    from ftc_ros.run.scenario import Scenario
    two = Scenario.paper("ftsmc", **{"fault2.enabled": True, "fault2.joint": "joint3", "fault2.onset": 2.0,
                                     "fault2.rho.form": "ramp", "fault2.rho.amplitude": 0.9})
    assert sorted(f.joint for f in two.faults.faults) == [1, 2]
    with pytest.raises(ValueError, match="at most one fault per joint"):
        Scenario.paper("ftsmc", **{"fault2.enabled": True, "fault2.joint": "joint2"})
    with pytest.raises(ValueError, match="fault2.joint"):
        Scenario.paper("ftsmc", **{"fault2.enabled": True})
    with pytest.raises(ValueError, match="lock-in-place"):
        Scenario.paper("ftsmc", **{"fault2.enabled": True, "fault2.joint": "joint1", "fault2.rho.form": "ramp",
                                   "fault2.rho.amplitude": 1.0})

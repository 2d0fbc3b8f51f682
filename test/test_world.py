"""More of the world: torque limits (the paper's scenario unchanged when they are off)."""

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState

from ftc_ros.scenario import Scenario, load_params_file, saturation_from_params
from ftc_ros.simulator import simulate

TX60L = [126.0, 47.0, 32.0]


def test_saturation_limits_the_delivered_torque_and_reports_time_and_peak():
    flat = {**load_params_file(), "control_law": "nn_stsmc", "duration": 7.0, "actuator.saturate": True,
            "actuator.effort_limits": TX60L}
    run = simulate(Scenario.from_params(flat))
    assert np.all(np.abs(run.tau_delivered) <= np.array(TX60L) + 1e-12)
    assert run.run["saturated_time_s"] > 0 and run.run["peak_demand_nm"][1] > 47.0
    assert run.run["effort_limits_nm"] == TX60L
    summary = run.summary("simulate")
    assert not summary["comparable_to_paper"] and any("actuator.saturate" in d for d in summary["paper_differences"])
    free = simulate(Scenario.from_params({**flat, "actuator.saturate": False}))
    assert "saturated_time_s" not in free.run and np.abs(free.tau_delivered[:, 1]).max() > 47.0


def test_effort_limits_default_to_the_urdf_and_bad_ones_are_refused():
    sc = Scenario.paper("ftsmc")
    assert saturation_from_params({"actuator.saturate": False}, sc.model) is None
    assert saturation_from_params({"actuator.saturate": True}, sc.model).tolist() == \
        np.asarray(sc.model.model.effortLimit).tolist()
    assert saturation_from_params({"actuator.saturate": True, "actuator.effort_limits": [0.0, 47.0, 0.0]},
                                  sc.model).tolist()[1] == 47.0
    with pytest.raises(ValueError, match="must be >= 0"):
        saturation_from_params({"actuator.saturate": True, "actuator.effort_limits": [-1.0]}, sc.model)
    with pytest.raises(ValueError, match="3 finite numbers"):
        saturation_from_params({"actuator.saturate": True, "actuator.effort_limits": [1.0, 2.0]}, sc.model)


def test_saturation_switched_on_at_run_time_shows_on_fault_status(graph):
    status = graph.watch("/fault_status", DiagnosticArray)
    states = graph.watch("/joint_states", JointState)
    graph.start("trajectory_node", "-p", "use_sim_time:=true")
    graph.start("controller_node", "-p", "use_sim_time:=true")
    graph.start("plant_node", "-p", "duration:=0.0", "-p", "wait_for_subscribers:=1", "-p", "fault.onset:=0.0")
    graph.wait_for(lambda: len(states) > 100, 60, "the loop to run")
    bad = graph.set_params("/plant", actuator__effort_limits=[1.0, -2.0, 3.0])[0]
    assert not bad.successful and "actuator.effort_limits" in bad.reason
    assert all(r.successful for r in graph.set_params("/plant", actuator__effort_limits=[126, 20, 32],
                                                        actuator__saturate=True))
    n = len(states)
    graph.wait_for(lambda: len(states) > n + 500, 60, "more of the run")

    def saturated():
        for arr in list(status)[-20:]:
            for s in arr.status:
                values = {kv.key: kv.value for kv in s.values}
                if s.name == "plant: run" and float(values.get("saturated_time_s", 0)) > 0:
                    return values
        return None
    graph.wait_for(saturated, 30, "saturation on /fault_status")
    assert saturated()["effort_limits_nm"] == "126 20 32"
    late = [m for m in list(states)[n + 100:]]
    assert late and max(abs(m.effort[1]) for m in late) <= 20.0 + 1e-9

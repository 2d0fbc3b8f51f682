"""One declaration per parameter: the generated records and tables are fresh, the records check at
construction and on every change, and the core reads them, not a restated default."""

import ast
import dataclasses
from pathlib import Path

import pytest

from ftc_ros.params.doc import parameters_markdown
from ftc_ros.params.record import records_source
from ftc_ros.params.records import ControllerParams, FoxgloveParams, LinkParams, PlantParams, TrajectoryParams
from ftc_ros.params.schema import NODES
from ftc_ros.rules import ParamError

ROOT = Path(__file__).resolve().parents[1]
NAMES = ["joint1", "joint2", "joint3"]


def test_the_generated_records_and_tables_are_fresh():
    """Regenerate with ./scripts/gen-params."""
    assert (ROOT / "ftc_ros/params/records.py").read_text() == records_source(), "run ./scripts/gen-params"
    assert (ROOT / "docs/parameters.md").read_text() == parameters_markdown(), "run ./scripts/gen-params"


def test_every_node_builds_its_record_from_the_declarations_alone():
    plant = PlantParams.build({}, NAMES)
    assert plant.fault_joint == "joint2" and plant.uncertainty_enabled is True   # the packaged file's, not false
    assert plant["fault.rho.amplitude"] == plant.fault_rho_amplitude == 0.5
    assert ControllerParams.build({}, NAMES)["nn_stsmc.eta"] is not None
    assert TrajectoryParams.build({}, NAMES).horizon == 0.2
    assert LinkParams.build({}).link_mode == "lockstep" and FoxgloveParams.build({}).writable == ("",)
    with pytest.raises(dataclasses.FrozenInstanceError):
        plant.duration = 3.0   # type: ignore[misc]
    with pytest.raises(KeyError, match="not a parameter of /plant"):
        plant["control_law"]


def test_an_integer_for_a_double_is_its_float_and_a_list_a_tuple():
    plant = PlantParams.build({"duration": 3, "initial_positions": [0, 0.1, 0]}, NAMES)
    assert plant.duration == 3.0 and isinstance(plant.duration, float)
    assert plant.initial_positions == (0, 0.1, 0) and plant.flat()["initial_positions"] == [0, 0.1, 0]


@pytest.mark.parametrize("values, words", [
    ({"duration": -1.0}, "duration must be a finite number >= 0"),
    ({"fault.kind": "frozen"}, "fault.kind must be one of"),
    ({"fault.joint": True}, "fault.joint must be a joint name"),
    ({"fault.joint": "elbow"}, "unknown fault joint 'elbow'"),
    ({"fault2.enabled": True, "fault2.joint": "joint2"}, "joint"),            # the same joint as fault's
    ({"fault2.enabled": True}, "fault2.joint"),                               # no joint named
    ({"integration_step": 0.01}, "integration_step must be <= control_period"),
    ({"events": ["soon:/plant:duration=3"]}, "events must be a list of T:NODE:NAME=VALUE"),
    ({"initial_positions": [0.0, 0.0]}, "3 values, one per joint"),
])
def test_the_plant_record_refuses_what_its_rules_refuse(values, words):
    with pytest.raises(ValueError, match=words):
        PlantParams.build(values, NAMES)


def test_a_gain_is_refused_by_its_own_declared_rule():
    with pytest.raises(ParamError, match="nn_stsmc.eta must be"):
        ControllerParams.build({"nn_stsmc.eta": -1.0}, NAMES)
    with pytest.raises(ParamError, match="ftsmc.c"):
        ControllerParams.build({"ftsmc.c": [1.0, 2.0]}, NAMES)   # shape: against the arm's 3 joints


def test_a_change_is_a_new_record_through_the_same_checks():
    plant = PlantParams.build({}, NAMES)
    later = plant.changed({"fault.onset": 7.0}, NAMES)
    assert later.fault_onset == 7.0 and plant.fault_onset == 5.0
    with pytest.raises(ParamError, match="fault.rho.form must be one of"):
        plant.changed({"fault.rho.form": "square"}, NAMES)
    with pytest.raises(ParamError, match="unknown parameter 'fault.onsett'.*did you mean fault.onset"):
        plant.changed({"fault.onsett": 7.0}, NAMES)


def test_every_declared_rule_is_executable():
    """No rule that passes everything: a value of the wrong type is refused by every declared rule."""
    for node in NODES.values():
        for name, p in node.table().items():
            assert not p.rule.check(object()), f"/{node.node} {name}: its rule accepts anything"


#: Layers that read values of other runs (a bag's stored parameters), where absence is data, not a default.
READS_RECORDS = ("bag/",)


def test_no_declared_parameter_read_with_a_restated_default_outside_params():
    declared = {name for node in NODES.values() for name in node.table()}
    found = []
    for path in (ROOT / "ftc_ros").rglob("*.py"):
        rel = path.relative_to(ROOT / "ftc_ros").as_posix()
        if rel.startswith(("params/", *READS_RECORDS)):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "get"
                    and len(node.args) == 2 and isinstance(node.args[0], ast.Constant)
                    and node.args[0].value in declared):
                found.append(f"ftc_ros/{rel}:{node.lineno} .get({node.args[0].value!r}, ...)")
    assert not found, "\n".join(found)

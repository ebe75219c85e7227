"""LunarRoverChassis.fmu, the rover's body as an FMU of its own: clean in both
validators, its model description read by fmpy as its table declares it, and fmpy runs at rest
and with a force under one corner (ISO 8855 signs)."""

import os
from pathlib import Path

import fmpy
import numpy as np
import pytest

import contract
import helpers

#: Its modelIdentifier (its table: modelDescription/src/models/rover_chassis.rs).
CHASSIS_IDENTIFIER = "LunarRoverChassis"

#: The corners, front left, front right, rear left, rear right.
CORNERS = ["FL", "FR", "RL", "RR"]

#: The outputs that depend on the input forces directly (all four of them).
DIRECT = ["a_heave", "a_pitch", "a_roll", "a_seat_L", "a_seat_R"]


@pytest.fixture(scope="module")
def chassis_fmu(fmu_path):
    """LunarRoverChassis.fmu, built by packaging next to the quarter car (LRQC_CHASSIS_FMU overrides)."""
    default = Path(fmu_path).with_name(f"{CHASSIS_IDENTIFIER}.fmu")
    path = Path(os.environ.get("LRQC_CHASSIS_FMU", default))
    if not path.is_file():
        pytest.fail(f"{path} not found: build it with `cargo run --release -p packaging`")
    return path


def test_fmpy_validate_reports_no_problems(chassis_fmu):
    rc, output, problems = helpers.fmpy_validate(chassis_fmu)
    assert problems == [] and rc == 0, f"fmpy validate:\n{output}"


def test_fmutool_check_is_clean(chassis_fmu):
    rc, output, findings = helpers.fmutool_check(chassis_fmu)
    assert findings == [] and rc == 0, "fmutool -check reported:\n" + output
    assert "This FMU seems to be compliant with FMI-2.0." in output, output


def test_model_description_is_its_own(chassis_fmu):
    md = fmpy.read_model_description(str(chassis_fmu), validate=True)
    assert md.coSimulation.modelIdentifier == CHASSIS_IDENTIFIER
    assert md.modelExchange is None
    assert not md.coSimulation.canInterpolateInputs
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert inputs == [f"F_{c}" for c in CORNERS]
    by_name = {v.name: v for v in md.modelVariables}
    forces = {by_name[n] for n in inputs}
    for out in md.outputs:
        deps = set(out.dependencies or [])
        if out.variable.name in DIRECT:
            assert deps == forces, out.variable.name
        else:
            assert deps == set(), out.variable.name
    assert by_name["pitch"].displayUnit == "deg" and by_name["roll"].displayUnit == "deg"
    quarter = fmpy.read_model_description(str(Path(chassis_fmu).with_name(f"{contract.MODEL_IDENTIFIER}.fmu")))
    assert md.guid != quarter.guid


def test_at_rest_every_output_is_zero(chassis_fmu):
    r = fmpy.simulate_fmu(str(chassis_fmu), stop_time=1.0, output_interval=1e-3, fmi_type="CoSimulation")
    names = [n for n in r.dtype.names if n != "time"]
    assert len(names) == 31
    for n in names:
        assert np.all(r[n] == 0.0), n


def test_a_force_under_the_front_left_corner(chassis_fmu):
    outputs = [f"z_{c}" for c in CORNERS] + ["pitch", "roll", "a_seat_L", "a_seat_R", "a_w_rms_L", "mtvv_L"]
    r = fmpy.simulate_fmu(str(chassis_fmu), stop_time=2.0, output_interval=1e-3, start_values={"F_FL": 10.0},
                          output=outputs, fmi_type="CoSimulation")
    assert len(r) == 2001
    end = r[-1]
    assert all(np.isfinite(end[n]) for n in outputs)
    # The corner under the force rises most; the nose lifts (pitch < 0), the left side rises
    # (roll > 0), the left seat accelerates more than the right one.
    assert end["z_FL"] > max(end["z_FR"], end["z_RL"], end["z_RR"])
    assert end["pitch"] < 0.0 < end["roll"]
    assert end["a_seat_L"] > end["a_seat_R"]
    assert end["a_w_rms_L"] > 0.0 and end["mtvv_L"] > 0.0

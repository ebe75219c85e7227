"""Every FMU of the workspace (helpers.WORKSPACE_FMUS, each at target/fmu/<id>.fmu next to the
quarter car): fmpy validate and fmutool's checker clean, the DefaultExperiment through
fmpy.simulate_fmu with finite results, and an FMU-state round trip through fmpy's FMU2Slave
(get/set and serialize/deserialize, also into a second instance) that continues bit for bit.

Nothing here depends on the model: variables, outputs and the experiment come from each FMU's
own modelDescription.xml. (test_validation.py adds the quarter car's contract and what the
validators do not check; test_road_profile.py's validator runs are the RoadProfile case of
this loop.)"""

import math
import os
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave

import helpers

#: Wall-clock limit of one simulate_fmu run, s (as conftest's simulate fixture).
SIMULATION_TIMEOUT = 120.0


@pytest.fixture(scope="module", params=helpers.WORKSPACE_FMUS)
def workspace_fmu(request, fmu_path):
    """(model identifier, path) of one workspace FMU, built by packaging next to the quarter car."""
    path = Path(fmu_path).with_name(f"{request.param}.fmu")
    if not path.is_file():
        pytest.fail(f"{path} not found: build it with `cargo run --release -p packaging`")
    return request.param, path


@pytest.fixture(scope="module")
def described(workspace_fmu, work_dir):
    """(model description, extracted directory) of the FMU."""
    model_id, path = workspace_fmu
    md = fmpy.read_model_description(str(path), validate=True)
    assert md.coSimulation.modelIdentifier == model_id
    unzipdir = fmpy.extract(str(path), unzipdir=str(work_dir / f"workspace-{model_id}"))
    return md, unzipdir


def test_fmpy_validate_reports_no_problems(workspace_fmu):
    rc, output, problems = helpers.fmpy_validate(workspace_fmu[1])
    assert problems == [] and rc == 0, f"{workspace_fmu[0]}: fmpy validate:\n{output}"


def test_fmpy_sees_the_linux64_and_win64_binaries(workspace_fmu):
    """Both platforms are in the archive where fmpy (and every importer) looks for them; the
    suite builds with LUNAR_FMU_WIN64=require (tests/run_all.sh)."""
    model_id, path = workspace_fmu
    platforms = fmpy.supported_platforms(str(path))
    assert "linux64" in platforms, f"{model_id}: {platforms}"
    if os.environ.get("LUNAR_FMU_WIN64") == "require":
        assert "win64" in platforms, f"{model_id}: {platforms}"
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
        if "win64" in platforms:
            dll = z.read(f"binaries/win64/{model_id}.dll")
            assert dll[:2] == b"MZ", f"{model_id}: the win64 binary is no PE image"
    assert all(not n.startswith("binaries/") or n.split("/")[1] in ("linux64", "win64") for n in names), names


def test_fmutool_check_is_clean(workspace_fmu):
    rc, output, findings = helpers.fmutool_check(workspace_fmu[1])
    assert findings == [] and rc == 0, f"{workspace_fmu[0]}: fmutool -check reported:\n{output}"
    assert "This FMU seems to be compliant with FMI-2.0." in output, output
    assert "No semantic error against the FMI-2 standard." in output, output


def test_default_experiment_completes_with_finite_results(described):
    md, unzipdir = described
    ex = md.defaultExperiment
    start, stop, step = float(ex.startTime), float(ex.stopTime), float(ex.stepSize)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    # fmpy takes the start and stop time from the DefaultExperiment, the step size only if told
    r = fmpy.simulate_fmu(unzipdir, model_description=md, fmi_type="CoSimulation", output=outputs,
                          output_interval=step, timeout=SIMULATION_TIMEOUT)
    assert r["time"][0] == pytest.approx(start) and r["time"][-1] == pytest.approx(stop), (r["time"][0], r["time"][-1])
    assert len(r) == round((stop - start) / step) + 1, len(r)
    for name in outputs:
        assert np.all(np.isfinite(np.asarray(r[name], dtype=float))), f"{md.modelName}: {name} is not finite"


class Slave:
    """One FMU2Slave of the FMU, initialised with its start values, stepped on the grid k * h."""

    def __init__(self, md, unzipdir, name):
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.step = float(md.defaultExperiment.stepSize)
        self.outputs = [v for v in md.modelVariables if v.causality == "output" and v.type != "String"]
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def read(self):
        """Every output now, as floats (Integer, Enumeration and Boolean ones too)."""
        values = []
        for v in self.outputs:
            get = {"Real": self.fmu.getReal, "Boolean": self.fmu.getBoolean}.get(v.type, self.fmu.getInteger)
            values.append(float(get([v.valueReference])[0]))
        return values

    def run(self, first, n):
        """Steps first .. first + n - 1 (communication points k * h); the outputs after each."""
        rows = []
        for k in range(first, first + n):
            self.fmu.doStep(currentCommunicationPoint=k * self.step, communicationStepSize=self.step)
            rows.append(self.read())
        return rows

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def same_bits(a, b):
    """Row-wise identical floats (NaN never equal: the FMU hands out finite values only)."""
    return len(a) == len(b) and all(
        len(ra) == len(rb) and all(math.isfinite(x) and x.hex() == y.hex() for x, y in zip(ra, rb))
        for ra, rb in zip(a, b)
    )


def test_fmu_state_round_trip_continues_identically(described):
    md, unzipdir = described
    first, n = 50, 30
    slave = Slave(md, unzipdir, "round_trip")
    other = None
    try:
        slave.run(0, first)
        state = slave.fmu.getFMUstate()
        reference = slave.run(first, n)
        slave.fmu.setFMUstate(state)
        assert same_bits(slave.run(first, n), reference), f"{md.modelName}: get/setFMUstate"
        serialized = slave.fmu.serializeFMUstate(state)
        slave.fmu.freeFMUstate(state)
        assert isinstance(serialized, bytes) and len(serialized) > 0
        restored = slave.fmu.deSerializeFMUstate(serialized)
        slave.fmu.setFMUstate(restored)
        slave.fmu.freeFMUstate(restored)
        assert same_bits(slave.run(first, n), reference), f"{md.modelName}: serialize/deserialize"
        # A second instance, stepped elsewhere, takes the state over from the bytes alone.
        other = Slave(md, unzipdir, "round_trip_other")
        other.run(0, 7)
        restored = other.fmu.deSerializeFMUstate(serialized)
        other.fmu.setFMUstate(restored)
        other.fmu.freeFMUstate(restored)
        assert same_bits(other.run(first, n), reference), f"{md.modelName}: state in a second instance"
    finally:
        slave.free()
        if other is not None:
            other.free()

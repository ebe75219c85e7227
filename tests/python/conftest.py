"""Session fixtures: the FMU under test, its extracted copy, a work dir, partner FMUs, the default run.

Environment overrides (for proving the harness against another FMU):
  LRQC_FMU             path of the FMU to test (default: <repo>/target/fmu/LunarRoverQuarterCar.fmu)
  LRQC_CORE_REFERENCE  physics-core reference CSV (default: <repo>/target/core_reference/default.csv)
"""

import os
from pathlib import Path

import fmpy
import pytest

import contract
import helpers

#: Wall-clock limit of one simulate_fmu run, s.
SIMULATION_TIMEOUT = 120.0

#: Repository root (tests/python/ is two levels below it).
REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu_path():
    """Path of the built FMU; the test fails (not skips) when it is missing."""
    path = Path(os.environ.get("LRQC_FMU", REPO_ROOT / "target" / "fmu" / f"{contract.MODEL_IDENTIFIER}.fmu"))
    if not path.is_file():
        pytest.fail(f"FMU not found at {path}: build it with `cargo run --release -p packaging`")
    return path


@pytest.fixture(scope="session")
def core_reference_path():
    """Path of the physics core's reference CSV written by the Rust test suite (may not exist)."""
    return Path(os.environ.get("LRQC_CORE_REFERENCE", REPO_ROOT / "target" / "core_reference" / "default.csv"))


@pytest.fixture(scope="session")
def work_dir(tmp_path_factory):
    """A session-wide temporary directory."""
    return tmp_path_factory.mktemp("lrqc")


@pytest.fixture(scope="session")
def model_description(fmu_path):
    """The FMU's model description, read (and XSD-validated) once."""
    return fmpy.read_model_description(str(fmu_path), validate=True)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, work_dir):
    """The FMU extracted once, so that each simulation does not unzip it again."""
    return Path(fmpy.extract(str(fmu_path), unzipdir=str(work_dir / "extracted")))


@pytest.fixture(scope="session")
def simulate(unzipdir, model_description):
    """simulate_fmu on the extracted FMU as Co-Simulation, with the model description read once.

    fmpy's `timeout` (wall-clock seconds) ends a run that stalls (e.g. an FMU that keeps returning
    fmi2Discard without fmi2Terminated): the result then stops early and the time checks fail.
    """
    def run(**kwargs):
        kwargs.setdefault("fmi_type", "CoSimulation")
        kwargs.setdefault("timeout", SIMULATION_TIMEOUT)
        return fmpy.simulate_fmu(str(unzipdir), model_description=model_description, **kwargs)
    return run


@pytest.fixture(scope="session")
def default_result(simulate):
    """The DefaultExperiment (0..10 s) sampled at every 1e-3 s communication point."""
    _, _, step, _ = contract.DEFAULT_EXPERIMENT
    return simulate(output_interval=step)


@pytest.fixture(scope="session")
def partner_fmus(work_dir):
    """The RoadSource and Seat partner FMUs, built with pythonfmu."""
    dest = work_dir / "partners"
    return {
        "road": helpers.build_partner("road_source.py", dest),
        "seat": helpers.build_partner("seat.py", dest),
    }

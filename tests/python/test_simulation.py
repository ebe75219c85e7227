"""The DefaultExperiment run by fmpy: plausibility, agreement with a low-level run and the core."""

import numpy as np
import pytest

import contract
import helpers

#: Communication step of the DefaultExperiment, s.
STEP = contract.DEFAULT_EXPERIMENT[2]


def test_default_run_covers_the_experiment(default_result):
    start, stop, step, _ = contract.DEFAULT_EXPERIMENT
    t = default_result["time"]
    assert len(t) == round((stop - start) / step) + 1
    assert t[0] == start and t[-1] == pytest.approx(stop, abs=1e-12)


def test_default_run_has_the_expected_columns(default_result):
    assert default_result.dtype.names[0] == "time"
    assert sorted(default_result.dtype.names[1:]) == sorted(contract.OUTPUTS)


def test_default_run_is_finite(default_result):
    bad = [n for n in contract.REAL_OUTPUTS if not np.all(np.isfinite(default_result[n]))]
    assert bad == [], f"non-finite values in {bad}"


def test_default_run_moves_on_the_class_e_road(default_result):
    for name in ("y1", "y2"):
        ptp = float(np.ptp(default_result[name]))
        assert ptp > 1e-3, f"{name} peak-to-peak {ptp} m <= 1 mm on the default class E road"


def test_contact_force_is_never_negative(default_result):
    fz = default_result["Fz"]
    assert fz.min() >= 0.0, f"min Fz = {fz.min()} N at t = {default_result['time'][fz.argmin()]} s"


def test_matches_low_level_fmu2slave_runs(default_result, unzipdir, model_description):
    """A doStep loop at 1e-3 through FMU2Slave equals simulate_fmu's run (same FMU: rounding only).

    A second instance with other parameters is stepped interleaved in the same process: it must not
    disturb the first (no shared state) and must itself differ (the parameters act).
    """
    start, stop, step, tol = contract.DEFAULT_EXPERIMENT
    names = contract.REAL_OUTPUTS
    a = helpers.LowLevelRun(unzipdir, model_description, "instanceA")
    b = helpers.LowLevelRun(unzipdir, model_description, "instanceB", integer_start={"road_class": 1, "seed": 7})
    a.initialize(tol, start, stop, names)
    b.initialize(tol, start, stop, names)
    n = round((stop - start) / step)
    for k in range(n):
        a.step(k, step)
        b.step(k, step)
    ra, rb = a.finish(), b.finish()
    np.testing.assert_array_equal(ra["time"], default_result["time"])
    for name in names:
        np.testing.assert_allclose(ra[name], default_result[name], rtol=1e-12, atol=1e-12, err_msg=name)
    assert np.max(np.abs(rb["y2"] - ra["y2"])) > 1e-4, "road_class=A, seed=7 gave the class E run"
    assert all(np.all(np.isfinite(rb[name])) for name in names)


def _core_reference(path):
    if not path.is_file():
        pytest.skip(f"physics-core reference {path} not found (written by the Rust test suite)")
    with open(path, encoding="utf-8") as f:
        header = [name.strip().strip('"') for name in f.readline().split(",")]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    assert data.shape[1] == len(header), f"{path}: {len(header)} header names, {data.shape[1]} columns"
    ref = np.rec.fromarrays(data.T, names=header)
    missing = {"time", "y1", "y2", "Fz", "a_w_rms"} - set(header)
    assert not missing, f"{path} lacks columns {sorted(missing)}"
    return ref


def _aligned(result, ref):
    """Rows of `result` at the reference's times (which must be communication points)."""
    idx = np.rint(ref["time"] / STEP).astype(int)
    assert idx.min() >= 0 and idx.max() < len(result), "reference times outside the default run"
    assert np.allclose(result["time"][idx], ref["time"], rtol=0, atol=1e-9), "reference times off the 1e-3 grid"
    return result[idx]


def test_a_w_rms_matches_the_physics_core(default_result, core_reference_path):
    ref = _core_reference(core_reference_path)
    got = _aligned(default_result, ref)
    np.testing.assert_allclose(got["a_w_rms"], ref["a_w_rms"], rtol=1e-9, atol=1e-15)
    assert got["a_w_rms"][-1] == pytest.approx(ref["a_w_rms"][-1], rel=1e-9)


def test_trajectory_matches_the_physics_core(default_result, core_reference_path):
    ref = _core_reference(core_reference_path)
    got = _aligned(default_result, ref)
    for name in ("y1", "y2", "Fz"):
        scale = float(np.max(np.abs(ref[name])))
        np.testing.assert_allclose(got[name], ref[name], rtol=1e-9, atol=1e-9 * scale, err_msg=name)

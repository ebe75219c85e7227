"""System co-simulation: RoadSource.h -> quarter.q_ext, quarter.a1 -> Seat.a_in (ecospy, SSP)."""

import numpy as np
import pytest
from ecospy import EcosSimulation, EcosSimulationStructure
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd

import contract
import helpers

#: Communication step, s, and stop time, s, of the system runs.
STEP, STOP = 1e-3, 6.0
#: RoadSource's default sine (partners/road_source.py): amplitude, m, and frequency, Hz. The
#: frequency is well below the wheel-on-soil mode (f_mode1 about 2.1 Hz), where the wheel follows
#: the road almost one to one (at 1 Hz it overshoots: 26 mm for 20 mm).
AMPLITUDE, FREQUENCY = 0.02, 0.25
#: Transient excluded from the road-following checks, s.
SETTLE = 1.0

SIGNALS = ["time", "h", "q_ext", "q", "y2", "a1", "v1", "a_in", "a_used", "v_int"]


@pytest.fixture(scope="module")
def quarter_integer_view(fmu_path, work_dir):
    """Our FMU with its Enumerations declared as Integer, which ecos can set (see helpers.integer_view)."""
    dest = work_dir / "ecos"
    dest.mkdir(exist_ok=True)
    return helpers.integer_view(fmu_path, dest / f"{contract.MODEL_IDENTIFIER}.fmu")


def _record_ecos(sim):
    """Step an initialised ecos simulation to STOP, reading every signal after each step."""
    names = {
        "h": "road::h", "q_ext": "quarter::q_ext", "q": "quarter::q", "y2": "quarter::y2",
        "a1": "quarter::a1", "v1": "quarter::v1", "a_in": "seat::a_in", "a_used": "seat::a_used",
        "v_int": "seat::v_int",
    }
    rows = []
    for _ in range(round(STOP / STEP)):
        t = sim.step()
        rows.append(tuple([t] + [sim.get_real(v) for v in names.values()]))
    sim.terminate()
    return np.array(rows, dtype=[(n, np.float64) for n in SIGNALS])


def _check_coupling(r):
    """The road drives the wheel, and the Seat received our a1 at every communication point."""
    n = round(STOP / STEP)
    assert len(r) == n and r["time"][-1] == pytest.approx(STOP, abs=1e-9)
    for name in SIGNALS:
        assert np.all(np.isfinite(r[name])), f"non-finite {name}"
    np.testing.assert_allclose(r["h"], AMPLITUDE * np.sin(2 * np.pi * FREQUENCY * r["time"]), rtol=0, atol=1e-9,
                               err_msg="RoadSource is not the expected sine")
    # connections carry the values unchanged at the communication points
    np.testing.assert_array_equal(r["q_ext"], r["h"], err_msg="quarter.q_ext != road.h")
    np.testing.assert_array_equal(r["a_in"], r["a1"], err_msg="seat.a_in != quarter.a1")
    # the road under the wheel is the external input: the one given at point k (used during step k+1),
    # or the latest one, since q may be refreshed when q_ext is set (direct feed-through)
    used = np.allclose(r["q"][1:], r["q_ext"][:-1], rtol=0, atol=1e-9)
    latest = np.allclose(r["q"][1:], r["q_ext"][1:], rtol=0, atol=1e-9)
    assert used or latest, (f"quarter.q is not the road input (road_method not external?): "
                            f"max |q - q_ext| = {np.max(np.abs(r['q'] - r['q_ext']))} m")
    # the seat used, during step k+1, the a1 it was given at point k
    np.testing.assert_array_equal(r["a_used"][1:], r["a_in"][:-1], err_msg="seat did not consume a1")
    # the seat's integral of our a1 is our velocity change (rectangle rule on the 1 ms grid)
    dv = r["v1"] - r["v1"][0] + r["a1"][0] * STEP
    err = np.max(np.abs(r["v_int"] - dv))
    assert err < 0.02 * np.max(np.abs(dv)) + 1e-4, f"seat integral of a1 departs from v1 by {err} m/s"
    _check_wheel_follows_road(r["time"], r["y2"], r["h"])


def _check_wheel_follows_road(t, y2, h):
    """After the transient, y2 moves with the road sine, at about its amplitude."""
    late = t >= SETTLE
    y2, h = y2[late] - y2[late].mean(), h[late]
    corr = float(np.corrcoef(y2, h)[0, 1])
    assert corr > 0.99, f"correlation of y2 with the road input {corr}"
    amplitude = float(np.ptp(y2)) / 2
    assert amplitude == pytest.approx(AMPLITUDE, rel=0.05), f"y2 amplitude {amplitude} m for a {AMPLITUDE} m road"


def test_ecos_system_couples_road_and_seat(quarter_integer_view, partner_fmus):
    ss = EcosSimulationStructure()
    ss.add_model("quarter", quarter_integer_view)
    ss.add_model("road", partner_fmus["road"])
    ss.add_model("seat", partner_fmus["seat"])
    ss.make_real_connection("road::h", "quarter::q_ext")
    ss.make_real_connection("quarter::a1", "seat::a_in")
    assert ss.add_parameter_set("initial", {"quarter::road_method": contract.ROAD_METHOD_EXTERNAL})
    sim = EcosSimulation(structure=ss, step_size=STEP)
    try:
        assert sim.init(parameter_set="initial"), "ecos init failed"
        assert sim.get_integer("quarter::road_method") == contract.ROAD_METHOD_EXTERNAL
        _check_coupling(_record_ecos(sim))
    finally:
        sim.free()
        ss.free()


def test_ecos_runs_the_system_from_an_ssp(quarter_integer_view, partner_fmus, work_dir):
    ssp = helpers.write_ssp(work_dir / "ecos_system.ssp", quarter_integer_view, partner_fmus["road"],
                            partner_fmus["seat"], contract.ROAD_METHOD_EXTERNAL, STOP)
    sim = EcosSimulation(ssp_path=str(ssp), step_size=STEP)
    try:
        # ecos applies an SSD parameter set only when init() names it
        assert sim.init(parameter_set=helpers.SSP_PARAMETER_SET), "ecos init failed"
        assert sim.get_integer("quarter::road_method") == contract.ROAD_METHOD_EXTERNAL
        _check_coupling(_record_ecos(sim))
    finally:
        sim.free()


def test_fmpy_runs_the_system_from_an_ssp(fmu_path, partner_fmus, work_dir):
    ssp = helpers.write_ssp(work_dir / "fmpy_system.ssp", fmu_path, partner_fmus["road"],
                            partner_fmus["seat"], contract.ROAD_METHOD_EXTERNAL, STOP)
    ssd = read_ssd(str(ssp))  # validates SystemStructure.ssd against the SSP 1.0 schema
    # fmpy's simulate_ssp takes the parameters as an argument: pass the SSD's own binding
    parameters = [
        Parameter(name=f"{c.name}.{p.name}", type=p.type, value=p.value)
        for c in find_components(ssd.system)
        for b in c.parameterBindings
        for s in b.parameterValues
        for p in s.parameters
    ]
    assert [p.name for p in parameters] == ["quarter.road_method"]
    r = simulate_ssp(str(ssp), stop_time=STOP, step_size=STEP, parameter_set=ParameterSet(parameters=parameters))
    # fmpy's rows hold the values after the step that starts at `time`
    t = r["time"] + STEP
    np.testing.assert_array_equal(r["quarter.q_ext"], r["road.h"])
    np.testing.assert_array_equal(r["seat.a_in"], r["quarter.a1"])
    np.testing.assert_array_equal(r["seat.a_used"][1:], r["quarter.a1"][:-1])
    np.testing.assert_allclose(r["quarter.q"][1:], r["road.h"][:-1], rtol=0, atol=1e-9,
                               err_msg="quarter.q is not the road input of the step: road_method not external?")
    assert t[-1] == pytest.approx(STOP, abs=1e-9)
    assert all(np.all(np.isfinite(r[name])) for name in r.dtype.names)
    _check_wheel_follows_road(t, r["quarter.y2"], r["road.h"])

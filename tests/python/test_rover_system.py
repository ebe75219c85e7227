"""LunarRover.ssp, the rover as a system of five FMUs (LunarRoverChassis and four LunarRoverCorner:
FL, FR, RL, RR), in two masters: ecos (ecospy, from the SSP) and fmpy's simulate_ssp, each checked
against the monolithic rover of the same vehicle (LunarRover_reference.csv, written by packaging
next to the SSP from the same Rust setup): the static equilibrium exact, and the chassis heave,
pitch and roll converging at first order as the communication step falls.

The SSP binds two parameter sets, both with the chassis' force prediction: `rover` (the LRV-class
body, whose light roll mode makes the coupling inaccurate above 2 ms: checked from 2 ms to 0.5 ms)
and `rover_decoupled` (the inertias that decouple the corners: checked from 10 ms to 1 ms)."""

import math
import zipfile

import numpy as np
import pytest
from ecospy import EcosSimulation
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd

from conftest import REPO_ROOT

SSP = REPO_ROOT / "target" / "fmu" / "LunarRover.ssp"
REFERENCE = REPO_ROOT / "target" / "fmu" / "LunarRover_reference.csv"
CORNERS = ("FL", "FR", "RL", "RR")
#: Sampling of the comparison, s (the reference's).
EVERY = 0.01
#: Simulated time of each run, s (the SSD's DefaultExperiment).
STOP = 10.0
#: (parameter set, communication steps, bound on max |system - monolithic| / peak-to-peak at the
#: smallest step for heave, pitch, roll): the bounds are about 1.5 times what was measured.
CASES = [
    ("rover", (0.002, 0.001, 0.0005), (0.01, 0.03, 0.02)),
    ("rover_decoupled", (0.01, 0.005, 0.002, 0.001), (0.015, 0.015, 0.01)),
]


@pytest.fixture(scope="module")
def ssp():
    if not SSP.is_file() or not REFERENCE.is_file():
        pytest.fail(f"{SSP} or {REFERENCE} not found: build them with `cargo run --release -p packaging`")
    return SSP


@pytest.fixture(scope="module")
def reference(ssp):
    """The monolithic rover: time and heave, pitch, roll of each parameter set, every 10 ms."""
    data = np.genfromtxt(REFERENCE, delimiter=",", names=True)
    return {
        s: np.column_stack([data[f"{q}_{s}"] for q in ("heave", "pitch", "roll")])
        for s, _, _ in CASES
    } | {"time": data["time"]}


def ssd_parameters(ssd, set_name):
    """The SSD's own parameter bindings of set `set_name`, as fmpy's simulate_ssp takes them."""
    return [
        Parameter(name=f"{c.name}.{p.name}", type=p.type, value=p.value)
        for c in find_components(ssd.system)
        for b in c.parameterBindings
        for s in b.parameterValues
        if s.name == set_name
        for p in s.parameters
    ]


def ssd_values(ssd, set_name):
    """The SSD's parameter values of set `set_name` by `component.variable`, as numbers."""
    return {
        p.name: (int(p.value) if p.type == "Integer" else float(p.value))
        for p in ssd_parameters(ssd, set_name)
    }


def run_ecos(ssp, set_name, step, stop=STOP):
    """ecos from the SSP with parameter set `set_name`: heave, pitch, roll every EVERY s."""
    sim = EcosSimulation(ssp_path=str(ssp), step_size=step)
    try:
        assert sim.init(parameter_set=set_name), "ecos init failed"
        per = round(EVERY / step)
        rows = []
        for _ in range(round(stop / EVERY)):
            for _ in range(per):
                sim.step()
            rows.append([sim.get_real(f"chassis::{q}") for q in ("heave", "pitch", "roll")])
        sim.terminate()
    finally:
        sim.free()
    return np.array(rows)


def relative_errors(motion, reference):
    pp = np.ptp(reference, axis=0)
    return np.max(np.abs(motion - reference), axis=0) / pp


def test_the_ssd_is_valid_and_binds_every_corner_where_it_is(ssp):
    ssd = read_ssd(str(ssp))  # validates SystemStructure.ssd against the SSP 1.0 schema
    components = {c.name: c for c in find_components(ssd.system)}
    assert sorted(components) == sorted(("chassis",) + CORNERS)
    assert len(ssd.system.connections) == 12
    with zipfile.ZipFile(ssp) as z:
        names = z.namelist()
    assert "SystemStructure.ssd" in names
    assert {"resources/LunarRoverChassis.fmu", "resources/LunarRoverCorner.fmu"} <= set(names)
    for set_name, _, _ in CASES:
        p = ssd_values(ssd, set_name)
        wheelbase = p["chassis.wheelbase"]
        for c in CORNERS:
            assert p[f"{c}.x_offset"] == (0.0 if c[0] == "F" else -wheelbase), c
            assert p[f"{c}.track"] == (0 if c[1] == "L" else 1), c
            assert p[f"{c}.m1"] == pytest.approx(p["chassis.M"] / 4, rel=1e-15)
    rover, decoupled = (ssd_values(ssd, s) for s, _, _ in CASES)
    assert decoupled["chassis.I_roll"] == pytest.approx(rover["chassis.M"] * (rover["chassis.track"] / 2) ** 2)
    assert rover["chassis.I_roll"] < decoupled["chassis.I_roll"]


def test_ecos_starts_at_the_exact_static_equilibrium(ssp):
    sim = EcosSimulation(ssp_path=str(ssp), step_size=0.001)
    try:
        assert sim.init(parameter_set="rover"), "ecos init failed"
        for c in CORNERS:
            assert sim.get_real(f"chassis::z_{c}") == 0.0
            assert sim.get_real(f"chassis::v_{c}") == 0.0
            assert sim.get_real(f"{c}::F") == 0.0
            assert sim.get_real(f"chassis::F_{c}") == 0.0
            assert sim.get_real(f"{c}::Fz") == pytest.approx(sim.get_real(f"{c}::F_static") + 15 * 1.62, rel=1e-9)
        for q in ("heave", "pitch", "roll"):
            assert sim.get_real(f"chassis::{q}") == 0.0
        sim.terminate()
    finally:
        sim.free()


@pytest.mark.parametrize("set_name,steps,bound", CASES, ids=[c[0] for c in CASES])
def test_ecos_converges_to_the_monolithic_rover_at_first_order(ssp, reference, set_name, steps, bound):
    errors = [relative_errors(run_ecos(ssp, set_name, h), reference[set_name]) for h in steps]
    print(f"\nLunarRover.ssp in ecos, parameter set {set_name}: max |system - monolithic| / peak-to-peak")
    print("  step     heave     pitch     roll")
    for h, e in zip(steps, errors):
        print(f"  {h * 1e3:>4.1f} ms  {e[0]:.2e}  {e[1]:.2e}  {e[2]:.2e}")
    order = np.log(errors[0] / errors[-1]) / math.log(steps[0] / steps[-1])
    print(f"  observed order {order[0]:.2f} {order[1]:.2f} {order[2]:.2f}")
    for k in range(1, len(steps)):
        assert np.all(errors[k] < errors[k - 1]), f"the error grew from {steps[k - 1]} s to {steps[k]} s: {errors}"
    assert np.all(order > 0.9), f"observed order {order}"
    assert np.all(errors[-1] < np.array(bound)), f"errors at {steps[-1]} s: {errors[-1]} (bound {bound})"


def test_fmpy_simulate_ssp_runs_the_same_system(ssp, reference):
    ssd = read_ssd(str(ssp))
    # fmpy's simulate_ssp ignores the SSD's bindings: pass the SSD's own set. It starts every
    # connection at 0.0, which is the exact static equilibrium of these deviation variables.
    parameters = ssd_parameters(ssd, "rover")
    step = 0.001
    r = simulate_ssp(str(ssp), stop_time=STOP, step_size=step, parameter_set=ParameterSet(parameters=parameters))
    # fmpy's rows hold the values after the step that starts at `time`.
    t = r["time"] + step
    picks = [int(np.argmin(np.abs(t - tr))) for tr in reference["time"]]
    assert np.allclose(t[picks], reference["time"], atol=1e-9)
    motion = np.column_stack([r[f"chassis.{q}"][picks] for q in ("heave", "pitch", "roll")])
    assert np.all(np.isfinite(motion))
    ecos = run_ecos(ssp, "rover", step)
    # Both are Jacobi masters with held inputs on the same FMUs: the same numbers.
    np.testing.assert_allclose(motion, ecos, rtol=0, atol=1e-12)
    e = relative_errors(motion, reference["rover"])
    assert np.all(e < np.array([0.02, 0.06, 0.05])), f"fmpy at 1 ms against the monolithic rover: {e}"


def test_identical_tracks_give_no_roll_and_the_rear_follows_the_front(ssp):
    """With every corner on the left track, the system's roll stays exactly 0, and each rear
    wheel crosses the road its front wheel crossed, a wheelbase later."""
    ssd = read_ssd(str(ssp))
    corner_tracks = {f"{c}.track" for c in CORNERS}
    parameters = [
        Parameter(name=p.name, type=p.type, value="0" if p.name in corner_tracks else p.value)
        for p in ssd_parameters(ssd, "rover")
    ]
    step = 0.001
    r = simulate_ssp(str(ssp), stop_time=3.0, step_size=step, parameter_set=ParameterSet(parameters=parameters))
    assert np.all(r["chassis.roll"] == 0.0)
    assert np.ptp(r["chassis.pitch"]) > 1e-4
    dx_road = 0.01  # the corners' default road grid: the AR(1) road is linear between its nodes
    for front, rear in (("FL", "RL"), ("FR", "RR")):
        # The rear wheel's road height at its X is the front wheel's at the same X: where the two
        # front samples around the rear wheel's X lie on one road segment, the linear
        # interpolation of the front's heights is exact.
        x_front, q_front = r[f"{front}.X"], r[f"{front}.q"]
        x_rear, q_rear = r[f"{rear}.X"], r[f"{rear}.q"]
        j = np.searchsorted(x_front, x_rear)
        inside = (j > 0) & (j < len(x_front))
        j = np.clip(j, 1, len(x_front) - 1)
        lo, hi = x_front[j - 1], x_front[j]
        same_segment = inside & (np.floor(lo / dx_road + 1e-9) == np.floor(hi / dx_road - 1e-9))
        assert same_segment.sum() > 500, same_segment.sum()
        q_interp = np.interp(x_rear[same_segment], x_front, q_front)
        assert np.max(np.abs(q_rear[same_segment] - q_interp)) < 1e-12
        assert np.ptp(q_rear[same_segment]) > 1e-3

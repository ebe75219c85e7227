"""LunarRover.ssp, the rover as a system of five FMUs (LunarRoverChassis and four LunarRoverCorner:
FL, FR, RL, RR), in two masters: ecos (ecospy, from the SSP) and fmpy's simulate_ssp, each checked
against the monolithic rover of the same vehicle (LunarRover_reference.csv, written by packaging
next to the SSPs from the same Rust setup): the static equilibrium exact, and the chassis heave,
pitch and roll converging at first order as the communication step falls.

Packaging writes two SSPs, both with the chassis' force prediction: LunarRover.ssp (the LRV-class
body, whose light roll mode makes the coupling inaccurate above 2 ms: checked from 2 ms to 0.5 ms)
and LunarRover_decoupled.ssp (the inertias that decouple the corners: checked from 10 ms to 1 ms).
Each binds one parameter set, `rover`."""

import math
import zipfile

import numpy as np
import pytest
from ecospy import EcosSimulation
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd

from conftest import REPO_ROOT

FMU_DIR = REPO_ROOT / "target" / "fmu"
SSP = FMU_DIR / "LunarRover.ssp"
REFERENCE = FMU_DIR / "LunarRover_reference.csv"
#: The name of the parameter set each SSP binds.
SET = "rover"
CORNERS = ("FL", "FR", "RL", "RR")
#: Sampling of the comparison, s (the reference's).
EVERY = 0.01
#: Simulated time of each run, s (the SSD's DefaultExperiment).
STOP = 10.0
#: (SSP file stem = label of its reference columns, communication steps, bound on
#: max |system - monolithic| / peak-to-peak at the smallest step for heave, pitch, roll): the
#: bounds are about 1.5 times what was measured.
CASES = [
    ("rover", "LunarRover", (0.002, 0.001, 0.0005), (0.01, 0.03, 0.02)),
    ("rover_decoupled", "LunarRover_decoupled", (0.01, 0.005, 0.002, 0.001), (0.015, 0.015, 0.01)),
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
        label: np.column_stack([data[f"{q}_{label}"] for q in ("heave", "pitch", "roll")])
        for label, _, _, _ in CASES
    } | {"time": data["time"]}


def ssd_parameters(ssd, set_name=SET):
    """The SSD's own parameter bindings of set `set_name`, as fmpy's simulate_ssp takes them."""
    return [
        Parameter(name=f"{c.name}.{p.name}", type=p.type, value=p.value)
        for c in find_components(ssd.system)
        for b in c.parameterBindings
        for s in b.parameterValues
        if s.name == set_name
        for p in s.parameters
    ]


def ssd_values(ssd, set_name=SET):
    """The SSD's parameter values of set `set_name` by `component.variable`, as numbers."""
    return {
        p.name: (int(p.value) if p.type == "Integer" else float(p.value))
        for p in ssd_parameters(ssd, set_name)
    }


def run_ecos(ssp, step, stop=STOP):
    """ecos from the SSP with its parameter set: heave, pitch, roll every EVERY s."""
    sim = EcosSimulation(ssp_path=str(ssp), step_size=step)
    try:
        assert sim.init(parameter_set=SET), "ecos init failed"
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


def test_the_ssds_are_valid_and_bind_every_corner_where_it_is(ssp):
    values = {}
    for label, stem, _, _ in CASES:
        path = FMU_DIR / f"{stem}.ssp"
        ssd = read_ssd(str(path))  # validates SystemStructure.ssd against the SSP 1.0 schema
        components = {c.name: c for c in find_components(ssd.system)}
        assert sorted(components) == sorted(("chassis",) + CORNERS)
        assert len(ssd.system.connections) == 12
        # One parameter binding per component: an importer applies every binding it finds.
        assert all(len(c.parameterBindings) == 1 for c in components.values()), stem
        with zipfile.ZipFile(path) as z:
            names = z.namelist()
        assert "SystemStructure.ssd" in names
        assert {"resources/LunarRoverChassis.fmu", "resources/LunarRoverCorner.fmu"} <= set(names)
        p = ssd_values(ssd)
        wheelbase = p["chassis.wheelbase"]
        for c in CORNERS:
            assert p[f"{c}.x_offset"] == (0.0 if c[0] == "F" else -wheelbase), c
            assert p[f"{c}.track"] == (0 if c[1] == "L" else 1), c
            assert p[f"{c}.m1"] == pytest.approx(p["chassis.M"] / 4, rel=1e-15)
            assert p[f"{c}.k"] == p["chassis.k_coupling"] and p[f"{c}.c"] == p["chassis.c_coupling"]
        values[label] = p
    rover, decoupled = values["rover"], values["rover_decoupled"]
    assert decoupled["chassis.I_roll"] == pytest.approx(rover["chassis.M"] * (rover["chassis.track"] / 2) ** 2)
    assert rover["chassis.I_roll"] < decoupled["chassis.I_roll"]
    assert {k: v for k, v in rover.items() if "I_" not in k} == {k: v for k, v in decoupled.items() if "I_" not in k}


def test_ecos_starts_at_the_exact_static_equilibrium_and_a_standing_rover_stays_there(ssp):
    sim = EcosSimulation(ssp_path=str(ssp), step_size=0.001)
    try:
        assert sim.init(parameter_set=SET), "ecos init failed"
        for c in CORNERS:
            assert sim.get_real(f"chassis::z_{c}") == 0.0
            assert sim.get_real(f"chassis::v_{c}") == 0.0
            assert sim.get_real(f"{c}::F") == 0.0
            assert sim.get_real(f"chassis::F_{c}") == 0.0
            weight = sim.get_real(f"{c}::F_static") + sim.get_real(f"{c}::m2") * sim.get_real(f"{c}::g")
            assert sim.get_real(f"{c}::Fz") == pytest.approx(weight, rel=1e-9)
        for q in ("heave", "pitch", "roll"):
            assert sim.get_real(f"chassis::{q}") == 0.0
        # Standing still on its four different road heights, the rover stays at rest: the
        # corners' static sinkage is found to rounding.
        for c in CORNERS:
            sim.set_real(f"{c}::v", 0.0)
        for _ in range(1000):
            sim.step()
        moved = [abs(sim.get_real(f"chassis::{q}")) for q in ("heave", "pitch", "roll")]
        moved += [abs(sim.get_real(f"{c}::F")) for c in CORNERS]
        assert max(moved) < 1e-9, moved
        sim.terminate()
    finally:
        sim.free()


@pytest.mark.parametrize("label,stem,steps,bound", CASES, ids=[c[1] for c in CASES])
def test_ecos_converges_to_the_monolithic_rover_at_first_order(ssp, reference, label, stem, steps, bound):
    path = FMU_DIR / f"{stem}.ssp"
    errors = [relative_errors(run_ecos(path, h), reference[label]) for h in steps]
    print(f"\n{stem}.ssp in ecos: max |system - monolithic| / peak-to-peak")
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
    parameters = ssd_parameters(ssd)
    step = 0.001
    r = simulate_ssp(str(ssp), stop_time=STOP, step_size=step, parameter_set=ParameterSet(parameters=parameters))
    # fmpy's rows hold the values after the step that starts at `time`.
    t = r["time"] + step
    picks = [int(np.argmin(np.abs(t - tr))) for tr in reference["time"]]
    assert np.allclose(t[picks], reference["time"], atol=1e-9)
    motion = np.column_stack([r[f"chassis.{q}"][picks] for q in ("heave", "pitch", "roll")])
    assert np.all(np.isfinite(motion))
    ecos = run_ecos(ssp, step)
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
        for p in ssd_parameters(ssd)
    ]
    step = 0.001
    r = simulate_ssp(str(ssp), stop_time=3.0, step_size=step, parameter_set=ParameterSet(parameters=parameters))
    assert np.all(r["chassis.roll"] == 0.0)
    assert np.ptp(r["chassis.pitch"]) > 1e-4
    dx_road = 0.01  # the corners' default road grid: the AR(1) road is linear between its nodes
    wheelbase = ssd_values(ssd)["chassis.wheelbase"]
    speed = 10 / 3.6  # the corners' default v
    for front, rear in (("FL", "RL"), ("FR", "RR")):
        # The rear wheel's road height at its X is the front wheel's at the same X: where the two
        # front samples around the rear wheel's X lie on one road segment, the linear
        # interpolation of the front's heights is exact.
        x_front, q_front = r[f"{front}.X"], r[f"{front}.q"]
        x_rear, q_rear = r[f"{rear}.X"], r[f"{rear}.q"]
        # The rear wheel is a wheelbase behind: it reaches the front wheel's X wheelbase / v later.
        np.testing.assert_allclose(x_front - x_rear, wheelbase, rtol=0, atol=1e-9)
        t = r["time"] + step
        late = t > wheelbase / speed + step  # (interpolated inside the front record)
        delayed = np.interp(t[late] - wheelbase / speed, t, x_front)
        np.testing.assert_allclose(x_rear[late], delayed, rtol=0, atol=1e-9)
        j = np.searchsorted(x_front, x_rear)
        inside = (j > 0) & (j < len(x_front))
        j = np.clip(j, 1, len(x_front) - 1)
        lo, hi = x_front[j - 1], x_front[j]
        same_segment = inside & (np.floor(lo / dx_road + 1e-9) == np.floor(hi / dx_road - 1e-9))
        assert same_segment.sum() > 500, same_segment.sum()
        q_interp = np.interp(x_rear[same_segment], x_front, q_front)
        assert np.max(np.abs(q_rear[same_segment] - q_interp)) < 1e-12
        assert np.ptp(q_rear[same_segment]) > 1e-3

"""Model Exchange through fmpy: CVode and Euler run the default experiment for every
contact model ME accepts; CVode at rtol 1e-8 agrees with Co-Simulation on the class E road with
many lift-offs; the events are located (the same flights as CS); the refused configurations fail
at initialisation.

Co-Simulation reference: the same FMU with h_max = 1e-4 s. Its own accuracy, measured by halving
h_max (max difference over the 1 ms grid relative to peak-to-peak;
tests/quarter_car_model_exchange.rs, AGREEMENT_FACTOR): soil 3e-11 in y1 (converged to rounding), rigid wheel 4e-5 in y1 (its hard
impacts converge slowly). The 1e-4 bound of the issue is asserted on the point soil with every
load law; the rigid wheel's CVode run is bounded by 1e-3 (ten times the issue's bound, well
above the rigid CS refinement) and reported.
"""

import numpy as np
import pytest

from fmpy.fmi1 import FMICallException

import contract

#: Stop time and output interval of the DefaultExperiment, s.
START, STOP, STEP, _ = contract.DEFAULT_EXPERIMENT
#: The CS internal step of the reference, s.
CS_H_MAX = 1e-4
#: CVode's relative tolerance of the comparison.
RTOL = 1e-8
#: max |ME - CS| / peak-to-peak(CS) of y1 allowed (the issue's bound).
BOUND = 1e-4

CONTACT = {name: i + 1 for i, name in enumerate(contract.ENUMERATIONS["ContactModel"])}
LOAD_LAW = {name: i + 1 for i, name in enumerate(contract.ENUMERATIONS["LoadLaw"])}
ROAD_METHOD = {name: i + 1 for i, name in enumerate(contract.ENUMERATIONS["RoadMethod"])}

#: The configurations ME accepts: the rigid wheel and the point soil with every load law.
ACCEPTED = {"rigid": {"contact_model": CONTACT["rigid"]}}
ACCEPTED.update({
    f"soil/{law}": {"contact_model": CONTACT["soil"], "load_law": LOAD_LAW[law]}
    for law in contract.ENUMERATIONS["LoadLaw"]
})

COLUMNS = ["y1", "y2", "Fz", "a1", "z", "in_contact"]


def _me(simulate, solver, start_values, **kwargs):
    kwargs.setdefault("output_interval", STEP)
    if solver == "Euler":
        # fmpy's Euler steps at the output interval; the step must divide it
        kwargs.setdefault("step_size", STEP)
    kwargs.setdefault("output", COLUMNS)
    return simulate(fmi_type="ModelExchange", solver=solver, start_values=dict(start_values),
                    record_events=False, **kwargs)


def _cs(simulate, start_values):
    values = dict(start_values, h_max=CS_H_MAX)
    return simulate(fmi_type="CoSimulation", start_values=values, output_interval=STEP, output=COLUMNS)


def _check_covers_the_experiment(r, what):
    t = r["time"]
    n = round((STOP - START) / STEP) + 1
    assert len(t) == n, f"{what}: {len(t)} rows, expected {n} (a timeout or an early stop?)"
    assert t[-1] == pytest.approx(STOP, abs=1e-9), f"{what}: ends at {t[-1]}"
    for name in COLUMNS:
        assert np.all(np.isfinite(r[name])), f"{what}: non-finite {name}"


def _rel(a, b, name):
    """max |a - b| relative to the peak-to-peak of b."""
    return float(np.max(np.abs(a[name] - b[name])) / np.ptp(b[name]))


def _flights(in_contact):
    """Maximal runs of in_contact false at the output points, as (first, last) index pairs."""
    c = np.asarray(in_contact, dtype=bool)
    edges = np.diff(np.concatenate([[1], (~c).astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return list(zip(starts.tolist(), ends.tolist()))


def test_model_exchange_is_declared_beside_co_simulation(model_description):
    me, cs = model_description.modelExchange, model_description.coSimulation
    assert me is not None, "no <ModelExchange>"
    assert cs is not None and me.modelIdentifier == cs.modelIdentifier
    derivative_vars = [v for v in model_description.modelVariables if v.derivative is not None]
    assert model_description.numberOfContinuousStates == len(model_description.derivatives) > 0
    assert len(derivative_vars) == len(model_description.derivatives)
    assert model_description.numberOfEventIndicators >= 1
    names = [d.variable.derivative.name for d in model_description.derivatives]
    assert names[:5] == ["y1", "v1", "y2", "v2", "X"], names


@pytest.mark.parametrize("label", sorted(ACCEPTED))
@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_fmpy_runs_the_default_experiment_in_me(simulate, label, solver):
    r = _me(simulate, solver, ACCEPTED[label])
    _check_covers_the_experiment(r, f"{label}, {solver}")
    assert np.ptp(r["y1"]) > 1e-3, f"{label}, {solver}: y1 does not move on the class E road"
    assert r["Fz"].min() >= 0.0, f"{label}, {solver}: Fz < 0"


@pytest.fixture(scope="module")
def cs_runs(simulate):
    """The CS reference of every accepted configuration (h_max = CS_H_MAX)."""
    return {label: _cs(simulate, values) for label, values in ACCEPTED.items()}


@pytest.mark.parametrize("label", sorted(ACCEPTED))
def test_cvode_agrees_with_co_simulation(simulate, cs_runs, label):
    me = _me(simulate, "CVode", ACCEPTED[label], relative_tolerance=RTOL)
    cs = cs_runs[label]
    _check_covers_the_experiment(me, f"{label}, CVode")
    _check_covers_the_experiment(cs, f"{label}, CS")
    # An output point may be recorded at an event located a rounding error before it
    # (1.3859999998 s for 1.386 s): the same grid to 1e-9 s.
    np.testing.assert_allclose(me["time"], cs["time"], rtol=0, atol=1e-9)
    d = {name: _rel(me, cs, name) for name in ("y1", "y2", "Fz", "a1")}
    print(f"{label}: CVode rtol {RTOL:g} vs CS h_max {CS_H_MAX:g}, max |ME - CS| / ptp: "
          + ", ".join(f"{k} {v:.2e}" for k, v in d.items()))
    bound = BOUND
    assert d["y1"] <= bound, f"{label}: y1 differs by {d['y1']:.3e} of peak-to-peak (> {bound:g})"
    assert d["y2"] <= bound, f"{label}: y2 differs by {d['y2']:.3e} of peak-to-peak (> {bound:g})"


@pytest.mark.parametrize("label", sorted(ACCEPTED))
def test_cvode_locates_every_flight(simulate, cs_runs, label):
    """The class E road at 10 km/h lifts the wheel off many times: CVode's event location (the
    indicators' roots) gives the flights CS sees at the same output points."""
    me = _me(simulate, "CVode", ACCEPTED[label], relative_tolerance=RTOL)
    cs = cs_runs[label]
    f_me, f_cs = _flights(me["in_contact"]), _flights(cs["in_contact"])
    z_me = int(np.sum(np.diff(np.sign(me["z"])) != 0))
    z_cs = int(np.sum(np.diff(np.sign(cs["z"])) != 0))
    print(f"{label}: flights at the output points ME {len(f_me)}, CS {len(f_cs)}; "
          f"sign changes of z ME {z_me}, CS {z_cs}")
    assert len(f_cs) >= 5, f"{label}: only {len(f_cs)} flights in CS: the check would see nothing"
    assert len(f_me) == len(f_cs), f"{label}: ME flights {f_me} vs CS {f_cs}"
    # the same flights, to one output point at either end (the runs differ by their errors only)
    for (a, b), (c, d) in zip(f_me, f_cs):
        assert abs(a - c) <= 1 and abs(b - d) <= 1, f"{label}: ME flight {a}..{b} vs CS {c}..{d}"
    if label.startswith("soil"):
        assert z_me == z_cs, f"{label}: sign changes of z, ME {z_me} vs CS {z_cs}"


@pytest.mark.parametrize("values, why", [
    ({"contact_model": CONTACT["soil_hysteretic"]}, "soil_hysteretic"),
    ({"road_method": ROAD_METHOD["time_filter"]}, "time_filter"),
])
def test_refused_configurations_fail_at_initialisation(simulate, values, why):
    """The refusal (with its message, checked in tests/quarter_car_model_exchange.rs) is fmi2Error
    from fmi2ExitInitializationMode; Co-Simulation runs the same configuration."""
    with pytest.raises(FMICallException) as e:
        _me(simulate, "CVode", values, stop_time=0.01)
    assert (e.value.function, e.value.status) == ("fmi2ExitInitializationMode", 3), f"{why}: {e.value}"
    r = simulate(fmi_type="CoSimulation", start_values=dict(values), stop_time=0.01, output_interval=STEP)
    assert r["time"][-1] == pytest.approx(0.01), f"{why}: CS does not run it"



def test_external_road_runs_in_me(simulate):
    t = np.arange(START, STOP + STEP / 2, STEP)
    q = 0.02 * np.sin(2 * np.pi * 0.7 * t)
    signal = np.array(list(zip(t, q)), dtype=[("time", np.float64), ("q_ext", np.float64)])
    values = {"road_method": ROAD_METHOD["external"]}
    me = _me(simulate, "CVode", values, relative_tolerance=RTOL, input=signal, output=COLUMNS + ["q"])
    _check_covers_the_experiment(me, "external, CVode")
    np.testing.assert_allclose(me["q"], q, rtol=0, atol=1e-12, err_msg="ME: q is not the input q_ext")
    cs = simulate(fmi_type="CoSimulation", start_values=dict(values, h_max=CS_H_MAX), input=signal,
                  output_interval=STEP, output=COLUMNS)
    # fmpy interpolates a continuous input linearly in ME and holds it over each step in CS: the
    # two follow the same road within CS's held-input error at 1 ms (measured on a bump
    # road by test_input_derivatives.py).
    d = _rel(me, cs, "y2")
    print(f"external road: max |ME - CS| / ptp of y2 {d:.2e}")
    assert d <= 1e-2, f"external road: y2 of ME and CS differ by {d:.3e} of peak-to-peak"


def _bump(x):
    """The 50 mm high, 0.5 m long half-sine bump 0.5 m down the road: height m at distance x m."""
    return np.where((x > 0.5) & (x < 1.0), 0.05 * np.sin(np.pi * (x - 0.5) / 0.5), 0.0)


def _q_ext_table(t, v, repeat_rows):
    """The bump under the wheel at speed v m/s, as fmpy's input table at times t; with
    repeat_rows every row twice (fmpy takes a repeated time as an input event)."""
    q = _bump(v * t)
    if repeat_rows:
        t, q = np.repeat(t, 2), np.repeat(q, 2)
    return np.array(list(zip(t, q)), dtype=[("time", np.float64), ("q_ext", np.float64)])


def test_a_time_varying_input_in_me_needs_its_samples_as_events(simulate, model_description):
    """The documented recipe (src/README.md, the FMU's page) for an input that varies in time in
    Model Exchange: fmpy sets a table input only at output points and at the ends of CVode's
    steps, which grow to (stop - start)/50 (0.2 s here), so a 0.18 s bump can be stepped over;
    with every sample an input event and rtol 1e-7 the body follows Co-Simulation."""
    stop, dt = 10.0, 1e-3
    t = np.arange(0.0, stop + dt / 2, dt)
    v = float(next(x.start for x in model_description.modelVariables if x.name == "v"))
    values = {"road_method": ROAD_METHOD["external"]}
    ref = simulate(fmi_type="CoSimulation", start_values=dict(values, h_max=CS_H_MAX),
                   input=_q_ext_table(np.arange(0.0, stop + CS_H_MAX / 2, CS_H_MAX), v, False),
                   stop_time=stop, output_interval=CS_H_MAX, output=["y1"])
    ptp = np.ptp(ref["y1"])
    assert ptp > 0.1, f"the bump moves the body by {ptp} m only: the test case is wrong"

    def error(r):
        return float(np.max(np.abs(r["y1"] - np.interp(r["time"], ref["time"], ref["y1"]))) / ptp)

    plain = simulate(fmi_type="ModelExchange", solver="CVode", start_values=dict(values),
                     input=_q_ext_table(t, v, False), stop_time=stop, output_interval=dt,
                     record_events=False, output=["y1"])
    recipe = simulate(fmi_type="ModelExchange", solver="CVode", start_values=dict(values),
                      input=_q_ext_table(t, v, True), stop_time=stop, output_interval=dt,
                      relative_tolerance=1e-7, record_events=False, output=["y1"])
    print(f"bump through q_ext in ME, 10 s: max |y1 - CS| / ptp {error(plain):.2e} plain, "
          f"{error(recipe):.2e} with every sample an event and rtol 1e-7; body ptp "
          f"{np.ptp(plain['y1']):.4f} m plain, {np.ptp(recipe['y1']):.4f} m, CS {ptp:.4f} m")
    assert error(recipe) < 1e-3, f"the documented recipe is off by {error(recipe):.3e} of peak-to-peak"
    # What the documentation says happens without it (if fmpy starts to follow the bump, the
    # documentation must change).
    assert error(plain) > 0.1, "fmpy now follows the bump without the recipe: update the docs"

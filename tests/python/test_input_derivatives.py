"""Input derivatives in Co-Simulation through fmpy's FMU2Slave: a master loop
of the test's own feeds a bump road through q_ext at 1 ms communication steps, held or with the
slope of the interval to the next point as its first derivative (fmi2SetRealInputDerivatives),
against a reference at 10 us steps.

fmpy's own `simulate_fmu(..., set_input_derivatives=True)` cannot be used: its Input class
allocates the derivative buffer with 9 elements whatever the number of inputs
(`derivatives=(value_type * 9)()`), so with fewer inputs it raises "Can only assign sequence of
same size" at the first step."""

import numpy as np
from fmpy.fmi2 import FMU2Slave

BUMP_START, BUMP_LENGTH, BUMP_HEIGHT = 0.5, 0.5, 0.05  # m
STOP = 1.0  # s


def _bump(x):
    """The half-sine bump: height m at distance x m."""
    if BUMP_START <= x < BUMP_START + BUMP_LENGTH:
        return BUMP_HEIGHT * np.sin(np.pi * (x - BUMP_START) / BUMP_LENGTH)
    return 0.0


def _run(model_description, unzipdir, h, derivatives):
    """y1 every 1 ms to STOP with communication steps of h s."""
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    fmu = FMU2Slave(guid=model_description.guid, unzipDirectory=str(unzipdir),
                    modelIdentifier=model_description.coSimulation.modelIdentifier,
                    instanceName="bump")
    fmu.instantiate()
    try:
        # The external road, internal steps of at most 0.1 ms (what is measured is the input's
        # error over a communication step, not the scheme's).
        fmu.setInteger([vr["road_method"]], [4])
        fmu.setReal([vr["h_max"]], [1e-4])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        v = fmu.getReal([vr["v"]])[0]
        n, every = int(round(STOP / h)), int(round(1e-3 / h))
        out = [fmu.getReal([vr["y1"]])[0]]
        for i in range(n):
            t = i * h
            q = _bump(v * t)
            fmu.setReal([vr["q_ext"]], [q])
            if derivatives:
                fmu.setRealInputDerivatives([vr["q_ext"]], [1], [(_bump(v * (t + h)) - q) / h])
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if (i + 1) % every == 0:
                out.append(fmu.getReal([vr["y1"]])[0])
        fmu.terminate()
        return np.array(out)
    finally:
        fmu.freeInstance()


def test_input_derivatives_cut_the_held_input_error_tenfold(model_description, unzipdir):
    assert model_description.coSimulation.canInterpolateInputs
    reference = _run(model_description, unzipdir, 1e-5, False)
    ptp = np.ptp(reference)
    held = float(np.max(np.abs(_run(model_description, unzipdir, 1e-3, False) - reference)) / ptp)
    ramped = float(np.max(np.abs(_run(model_description, unzipdir, 1e-3, True) - reference)) / ptp)
    print(f"bump road at 1 ms, max |y1 - reference| / peak-to-peak: held {held:.2e}, "
          f"with input derivatives {ramped:.2e} ({held / ramped:.0f}x)")
    assert held > 1e-3, f"held error {held:.2e}: too small to measure a gain"
    assert ramped * 10 <= held, f"held {held:.2e}, with input derivatives {ramped:.2e}"


def _me_bump(model_description, unzipdir, h):
    """y1 every 1 ms to STOP through Model Exchange with fmpy's FMU2Model and an RK4 master of
    the test's own that sets q_ext at every evaluation of the right-hand side (fmpy's own ME
    loop applies continuous inputs only between its output points, which holds them)."""
    from fmpy.fmi2 import FMU2Model
    import ctypes
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    nx = model_description.numberOfContinuousStates
    fmu = FMU2Model(guid=model_description.guid, unzipDirectory=str(unzipdir),
                    modelIdentifier=model_description.modelExchange.modelIdentifier,
                    instanceName="bump_me")
    fmu.instantiate()
    try:
        fmu.setInteger([vr["road_method"]], [4])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        while fmu.newDiscreteStates()[0]:
            pass
        fmu.enterContinuousTimeMode()
        x = np.zeros(nx)
        dx = np.zeros(nx)
        ptr = lambda a: a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        fmu.getContinuousStates(ptr(x), nx)
        v = fmu.getReal([vr["v"]])[0]

        def f(t, state):
            fmu.setTime(t)
            fmu.setReal([vr["q_ext"]], [_bump(v * t)])
            s = np.ascontiguousarray(state)
            fmu.setContinuousStates(ptr(s), nx)
            fmu.getDerivatives(ptr(dx), nx)
            return dx.copy()

        n, every = int(round(STOP / h)), int(round(1e-3 / h))
        out = [x[0]]
        for i in range(n):
            t = i * h
            k1 = f(t, x)
            k2 = f(t + h / 2, x + h / 2 * k1)
            k3 = f(t + h / 2, x + h / 2 * k2)
            k4 = f(t + h, x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            f(t + h, x)
            fmu.completedIntegratorStep()
            if (i + 1) % every == 0:
                out.append(x[0])
        fmu.terminate()
        return np.array(out)
    finally:
        fmu.freeInstance()


def test_model_exchange_has_no_held_input_error(model_description, unzipdir):
    """The bump through Model Exchange, q_ext set at every evaluation: against the 10 us
    reference, far below the 1 ms held-input error of Co-Simulation."""
    names = [d.variable.derivative.name for d in model_description.derivatives]
    assert names[0] == "y1"
    reference = _run(model_description, unzipdir, 1e-5, False)
    ptp = np.ptp(reference)
    held = float(np.max(np.abs(_run(model_description, unzipdir, 1e-3, False) - reference)) / ptp)
    me = float(np.max(np.abs(_me_bump(model_description, unzipdir, 1e-4) - reference)) / ptp)
    print(f"bump road: CS held at 1 ms {held:.2e}, ME (RK4 0.1 ms, q_ext at every evaluation) "
          f"{me:.2e} of peak-to-peak ({held / me:.0f}x)")
    assert me * 10 <= held, f"ME {me:.2e}, CS held {held:.2e}"

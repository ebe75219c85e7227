"""Runs with every enumeration item, and the external road input."""

import numpy as np
import pytest

import contract

#: Stop time of the short runs, s.
SHORT_STOP = 1.0

CASES = [
    (param, item, value)
    for param, (type_name, _) in contract.ENUM_PARAMETERS.items()
    for value, item in enumerate(contract.ENUMERATIONS[type_name], start=1)
]


@pytest.mark.parametrize("param,item,value", CASES, ids=[f"{p}={i}" for p, i, _ in CASES])
def test_each_enumeration_item_runs(simulate, param, item, value):
    result = simulate(
        stop_time=SHORT_STOP,
        output_interval=contract.DEFAULT_EXPERIMENT[2],
        start_values={param: value},
        output=contract.OUTPUTS + [param],
    )
    assert result["time"][-1] == pytest.approx(SHORT_STOP, abs=1e-12)
    assert np.all(result[param] == value), f"{param} reads back {set(result[param])} instead of {value}"
    bad = [n for n in contract.REAL_OUTPUTS if not np.all(np.isfinite(result[n]))]
    assert bad == [], f"{param}={item}: non-finite values in {bad}"


def test_external_road_step_moves_the_wheel(simulate):
    """road_method=external with a 50 mm step of q_ext at 0.5 s: the wheel rises by about 50 mm."""
    step_time, height, stop = 0.5, 0.05, 3.0
    signal = np.array(
        [(0.0, 0.0), (step_time, 0.0), (step_time, height), (stop, height)],
        dtype=[("time", np.float64), ("q_ext", np.float64)],
    )
    result = simulate(
        stop_time=stop,
        output_interval=contract.DEFAULT_EXPERIMENT[2],
        start_values={"road_method": contract.ROAD_METHOD_EXTERNAL},
        input=signal,
    )
    t, q, y2 = result["time"], result["q"], result["y2"]
    before, after = t < step_time - 1e-9, t > step_time + 1e-3
    assert np.all(np.abs(q[before]) <= 1e-9), f"q before the step: max |q| = {np.abs(q[before]).max()} m"
    assert np.all(np.abs(q[after] - height) <= 1e-9), f"q after the step: {q[after].min()}..{q[after].max()} m"
    rise = y2[-1] - y2[before][-1]
    assert rise == pytest.approx(height, rel=0.1), f"y2 rose by {rise} m for a {height} m road step"

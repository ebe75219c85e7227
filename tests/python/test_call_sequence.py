"""The FMI calls fmpy makes, traced with fmi_call_logger."""

import re

import contract

LIFECYCLE = {
    "fmi2Instantiate", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2DoStep", "fmi2Terminate", "fmi2FreeInstance",
}


def test_call_sequence_and_statuses(simulate):
    n_steps = 10
    step = contract.DEFAULT_EXPERIMENT[2]
    lines = []
    simulate(stop_time=n_steps * step, output_interval=step, fmi_call_logger=lines.append)
    calls = [(line.split("(", 1)[0], line) for line in lines]
    sequence = [name for name, _ in calls if name in LIFECYCLE]
    assert sequence == (
        ["fmi2Instantiate", "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode"]
        + ["fmi2DoStep"] * n_steps
        + ["fmi2Terminate", "fmi2FreeInstance"]
    ), "\n".join(lines)
    for name, line in calls:
        if name == "fmi2FreeInstance":
            continue  # void: fmpy logs no result
        result = line.rsplit(" -> ", 1)
        assert len(result) == 2, f"no result logged: {line}"
        if name == "fmi2Instantiate":
            assert re.fullmatch(r"0x[0-9a-f]+", result[1]) and int(result[1], 16) != 0, line
        else:
            assert result[1] == "OK", f"{name} returned {result[1]}: {line}"

"""Partner FMU for the co-simulation tests: a seat fed with the sprung-mass acceleration."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class Seat(Fmi2Slave):
    """Records the acceleration it was given (a_used) and integrates it (v_int, rectangle rule)."""

    description = "seat that consumes an acceleration"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.a_in = 0.0
        self.a_used = 0.0
        self.v_int = 0.0
        self.register_variable(Real("a_in", causality=Fmi2Causality.input))
        self.register_variable(Real("a_used", causality=Fmi2Causality.output))
        self.register_variable(Real("v_int", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.a_used = self.a_in
        self.v_int += self.a_in * step_size
        return True

"""Partner FMU for the co-simulation tests: a road height source h(t) = amplitude * sin(2 pi f t)."""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class RoadSource(Fmi2Slave):
    """Sine road height, m, evaluated at the end of each communication step."""

    description = "sine road height source"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.amplitude = 0.02
        self.frequency = 0.25
        self.h = 0.0
        self.register_variable(Real("amplitude", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.tunable))
        self.register_variable(Real("frequency", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.tunable))
        self.register_variable(Real("h", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        t = current_time + step_size
        self.h = self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)
        return True
